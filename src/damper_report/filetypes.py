"""The recording file types, by suffix: the one list that the readers, the writers, the
fleet's discovery, ``--help`` and the messages name. Imports nothing, so that the command
line's help stays quick."""

DAQ_READERS = {".mf4": ("mdffile", "read_mdf"), ".tdms": ("tdmsfile", "read_tdms"),
               ".parquet": ("parquetfile", "read_parquet")}
"""Readers of the data-acquisition formats (module of ``recording``, function), by file
suffix (MDF4 and TDMS need an extra, see ``recording.daq``)."""
RECORDING_SUFFIXES = (".csv", ".xlsx", *DAQ_READERS)
"""Every recording file type the tool reads and writes."""
RECORDING_TYPES = ", ".join(RECORDING_SUFFIXES)
"""The file types as messages and help texts name them."""
