"""Values of a recording: the trip, its metadata, the expected channels and the load settings;
unit constants."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class TripMeta:
    """What is known of the trip besides the signals. Every field is optional in a file."""

    vehicle: str | None = None
    car: str | None = None
    datetime: str | None = None
    """ISO 8601 date and time of the trip start, as given."""
    speed_kmh: float | None = None
    load: str | None = None
    """Load condition, e.g. ``AW0`` (empty car)."""
    section: str | None = None
    """Track section."""
    direction: str | None = None
    source: str | None = None
    """File the recording came from."""
    extra: tuple[tuple[str, str], ...] = ()
    """Every other ``key: value`` of the metadata, in file order (e.g. simulated truth)."""

    def get(self, key: str, default: str | None = None) -> str | None:
        return dict(self.extra).get(key, default)


@dataclass(frozen=True, eq=False)
class Recording:
    """Signals of one trip. ``data`` is ``(n_samples, n_channels)`` in m/s² (float32 when read
    from a file, see ``load_recording``); ``roles`` maps each
    channel to its role (``carbody``, ``bogie``, ``axlebox``) or ``None`` for an unmapped one.
    The speed is no channel: it is ``speed_kmh``."""

    channels: tuple[str, ...]
    roles: tuple[str | None, ...]
    data: np.ndarray
    fs_hz: float
    meta: TripMeta = field(default_factory=TripMeta)
    speed_kmh: np.ndarray | None = None
    """Vehicle speed per sample (km/h), from a speed or distance column; None when the file
    has neither (``meta.speed_kmh``, a constant speed, may then apply)."""
    notes: tuple[str, ...] = ()
    """What reading the file changed that the results should say (empty cells interpolated)."""

    @property
    def duration_s(self) -> float:
        return self.data.shape[0] / self.fs_hz

    def by_role(self, role: str) -> list[int]:
        """Indices of the channels with ``role``, in channel order."""
        return [i for i, r in enumerate(self.roles) if r == role]


@dataclass(frozen=True)
class ChannelSpec:
    """A column expected in a recording and the role it plays. ``name`` is the canonical channel
    name in :attr:`Recording.channels` (default: the column name)."""

    column: str
    role: str | None
    required: bool = True
    name: str = ""

    def __post_init__(self) -> None:
        if not self.name:
            object.__setattr__(self, "name", self.column)


DEFAULT_CHANNELS = (
    ChannelSpec("carbody_lead", "carbody"),
    ChannelSpec("carbody_trail", "carbody", required=False),
    ChannelSpec("bogie_lead", "bogie"),
    ChannelSpec("axlebox_lead", "axlebox"),
    ChannelSpec("speed", "speed", required=False),
    ChannelSpec("distance", "distance", required=False),
)
"""The signals, and the vehicle's motion (role ``speed``: km/h or m/s; ``distance``: m or
km, differentiated): at most one of these two is read, the speed when both are there."""


@dataclass(frozen=True)
class LoadSettings:
    """How to read and check a recording (the ``channels`` and ``recording`` parts of a rule
    file). ``all_channels`` takes every numeric column instead of ``channels`` (general OMA:
    any quantity, each signal in its file's unit, no acceleration range check)."""

    channels: tuple[ChannelSpec, ...] = DEFAULT_CHANNELS
    time_column: str = "time"
    time_required: bool = False
    """The time column was mapped (``--channel time=…``): a recording without it is refused,
    its sample rate not taken from the metadata instead."""
    all_channels: bool = False
    units: str = "m/s2"
    """Units of the signals when the file does not say: ``m/s2`` or ``g``."""
    max_gap_s: float = 0.0
    """Gaps (runs of empty cells) up to this length (s) are linearly interpolated; longer ones
    are rejected."""
    band_hz: tuple[float, float] = (0.5, 3.0)
    """Band of interest: the sample rate must be at least ``min_fs_factor`` × the upper edge."""
    min_fs_factor: float = 4.0
    min_duration_s: float = 120.0
    """Shortest usable record (s)."""
    flat_std: float = 1e-6
    """A channel whose standard deviation (m/s²) is below this is flat (sensor dead)."""
    drop_constant: bool = False
    """Leave out a column whose samples are all equal, with a note, instead of refusing the
    file (general OMA, ``all_channels``: a dead sensor among many)."""
    clip_fraction: float = 0.01
    """A channel with more than this fraction of samples at its extreme values is clipped."""
    max_abs_m_s2: float = 5000.0
    """Largest plausible acceleration (m/s², about 500 g); a sample beyond it is refused."""


G_MS2 = 9.80665
"""Standard gravity (m/s²)."""

TIME_STEP_TOLERANCE = 0.01
"""Largest allowed deviation of one time step from the mean step, as a fraction of it."""
