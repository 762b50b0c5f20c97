"""Many trips: discovery, parallel analysis, the results store, and the fleet month
(summary, ranking, trends, prognosis) computed from the store."""

from ..atomic import content_sha256
from .discovery import find_trips
from .run import Job, RunReport, analyse_trip, run_fleet
from .store import SCHEMA_VERSION, TripRow, load_rows, open_store
from .trends import (
    CarRank, CarTrend, Failure, FleetMonth, FleetSettings, MonthPoint, Prognosis, Summary,
    check_month, fleet_month, fleet_settings, fleet_to_dict, prognosis,
)

__all__ = [
    "SCHEMA_VERSION", "CarRank", "CarTrend", "Failure", "FleetMonth", "FleetSettings", "Job",
    "MonthPoint", "Prognosis", "RunReport", "Summary", "TripRow", "analyse_trip",
    "check_month", "content_sha256", "find_trips", "fleet_month", "fleet_settings",
    "fleet_to_dict", "load_rows", "open_store", "prognosis", "run_fleet",
]
