"""Operational modal analysis: NExT / random decrement impulse responses, multi-channel LSCE,
stabilisation diagram and mode picking. Knows nothing of dampers or railways."""

from damper_report.oma.identify import identify
from damper_report.oma.serialize import identification_to_dict
from damper_report.oma.values import (Diagram, Identification, Missing, Mode, ModeTarget,
                                      OmaSettings, Pole, SubBand)

__all__ = ["Diagram", "Identification", "Missing", "Mode", "ModeTarget", "OmaSettings", "Pole",
           "SubBand", "identification_to_dict", "identify"]
