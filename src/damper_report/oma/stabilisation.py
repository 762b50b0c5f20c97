"""Stabilisation diagram: poles over model orders, stability codes, clusters and named modes."""

from __future__ import annotations

import statistics
from dataclasses import replace

import numpy as np
from scipy.cluster import hierarchy
from scipy.spatial.distance import squareform

from damper_report.oma.lsce import Poles, Regression, physical_poles, regression
from damper_report.oma.values import Missing, Mode, ModeTarget, OmaSettings, Pole


def mac(a: np.ndarray, b: np.ndarray) -> float:
    """Modal assurance criterion of two complex shapes (0 … 1)."""
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def normalise_shape(shape: np.ndarray) -> np.ndarray:
    """Scale a complex shape to max |φ| = 1 with its largest component at phase 0."""
    shape = np.asarray(shape, dtype=complex)
    return shape / shape[np.argmax(np.abs(shape))]


CODES = {(True, True): "s", (False, True): "v", (True, False): "d", (False, False): "f"}
"""Code of a frequency-stable pole by (damping stable, shape stable)."""


def _codes(cur: Poles, prev: Poles, settings: OmaSettings) -> list[str]:
    """Stability code of each pole of ``cur`` against the nearest (in frequency) pole of
    ``prev``."""
    if prev.frequency_hz.size == 0:
        return ["o"] * cur.frequency_hz.size
    k = np.argmin(np.abs(prev.frequency_hz[None, :] - cur.frequency_hz[:, None]), axis=1)
    f0, d0, shape0 = prev.frequency_hz[k], prev.damping_ratio[k], prev.shapes[k]
    freq_ok = np.abs(cur.frequency_hz - f0) <= settings.freq_tol * f0
    damp_ok = np.abs(cur.damping_ratio - d0) <= settings.damping_tol * d0
    macs = np.abs(np.sum(cur.shapes.conj() * shape0, axis=1)) ** 2 / (
        np.sum(np.abs(cur.shapes) ** 2, axis=1) * np.sum(np.abs(shape0) ** 2, axis=1))
    return [CODES[bool(d), bool(m)] if f else "o"
            for f, d, m in zip(freq_ok, damp_ok, macs >= settings.mac_min)]


def coded_poles(per_order: list[Poles], settings: OmaSettings) -> tuple[Pole, ...]:
    """Every physical pole of every order, coded against the order before it (the first
    order's poles are ``o``)."""
    empty = Poles(0, np.empty(0), np.empty(0), np.empty((0, 0), complex))
    return tuple(Pole(cur.order, f, d, shape, code)
                 for prev, cur in zip([empty, *per_order[:-1]], per_order)
                 for f, d, shape, code in zip(cur.frequency_hz.tolist(),
                                              cur.damping_ratio.tolist(), cur.shapes,
                                              _codes(cur, prev, settings)))


def clusters(poles: tuple[Pole, ...], settings: OmaSettings) -> list[list[Pole]]:
    """Column poles (codes ``column_codes``) grouped by average-linkage clustering; two poles
    are one tolerance apart when their frequencies differ by ``freq_tol`` or their MAC falls to
    ``mac_min``. Largest clusters first."""
    stable = [p for p in poles if p.code in settings.column_codes]
    if len(stable) < 2:
        return [stable] if stable else []
    freq = np.array([p.frequency_hz for p in stable])
    unit = np.array([p.shape for p in stable])
    unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    mac_matrix = np.abs(unit.conj() @ unit.T) ** 2
    df = np.abs(freq[:, None] - freq[None, :]) / np.minimum(freq[:, None], freq[None, :])
    dist = np.maximum(df / settings.freq_tol, (1.0 - mac_matrix) / (1.0 - settings.mac_min))
    np.fill_diagonal(dist, 0.0)
    labels = hierarchy.fcluster(hierarchy.linkage(squareform(dist, checks=False), "average"), 1.0,
                                criterion="distance")
    order = np.argsort(labels, kind="stable")
    cuts = np.flatnonzero(np.diff(labels[order])) + 1
    parts = np.split(order, cuts)
    middle = [statistics.median(freq[part].tolist()) for part in parts]
    rank = sorted(range(len(parts)), key=lambda k: (-parts[k].size, middle[k]))
    return [[stable[i] for i in parts[k]] for k in rank]


FRAGMENT_MAC = 0.5
"""Least MAC of the mean shapes of two pieces of one column (``joined``)."""


def joined(groups: list[list[Pole]], settings: OmaSettings) -> list[list[Pole]]:
    """``groups`` (largest first) with each one joined to the largest earlier group that has
    no pole at its orders, lies within ``freq_tol`` of it and has a mean shape alike (MAC ≥
    ``FRAGMENT_MAC``); largest first again. A column holds one pole per order, so such groups
    are pieces of one column: the shape of a weak mode drifts over the orders by more than
    ``mac_min``, and clustering cuts its column into pieces too short to be a mode."""
    shapes: dict[int, np.ndarray] = {}

    def shape(group: list[Pole]) -> np.ndarray:
        if id(group) not in shapes:
            shapes[id(group)] = mode_of(group).shape
        return shapes[id(group)]

    kept: list[tuple[list[Pole], float, set[int], list[Pole]]] = []
    for group in groups:
        freq, orders = statistics.median(p.frequency_hz for p in group), {p.order for p in group}
        home = next((k for k in kept if not orders & k[2]
                     and abs(freq / k[1] - 1) <= settings.freq_tol
                     and mac(shape(group), shape(k[3])) >= FRAGMENT_MAC), None)
        if home is None:
            kept.append((list(group), freq, orders, group))
        else:
            home[0].extend(group)
            home[2].update(orders)
    return [g for g, *_ in sorted(kept, key=lambda k: (-len(k[0]), k[1]))]


def mode_of(group: list[Pole]) -> Mode:
    """An unnamed mode from a cluster: median frequency and damping, standard deviations as spreads,
    shape = normalised mean of the phase-aligned, unit-norm pole shapes."""
    freq = np.array([p.frequency_hz for p in group])
    damp = np.array([p.damping_ratio for p in group])
    shapes = np.array([p.shape for p in group])
    middle = statistics.median(freq.tolist())
    c = shapes.conj() @ shapes[int(np.argmin(np.abs(freq - middle)))]
    aligned = shapes * (c / np.abs(c) / np.linalg.norm(shapes, axis=1))[:, None]
    return Mode(None, middle, statistics.median(damp.tolist()), float(freq.std()),
                float(damp.std()), normalise_shape(aligned.mean(axis=0)), tuple(group))


def phase_deg(shape: np.ndarray, channels: tuple[int, int]) -> float:
    """Phase of ``shape[i]`` relative to ``shape[j]`` in degrees (−180 … 180)."""
    i, j = channels
    return float(np.degrees(np.angle(shape[i] * np.conj(shape[j]))))


def _shape_ok(mode: Mode, target: ModeTarget, channels: tuple[int, int] | None) -> bool:
    if target.shape is None or channels is None:
        return True
    in_phase = abs(phase_deg(mode.shape, channels)) < 90.0
    return in_phase == (target.shape == "in_phase")


def _band(target: ModeTarget) -> str:
    return f"{target.low_hz:.2f}–{target.high_hz:.2f} Hz"


def is_mode(group: list[Pole], settings: OmaSettings) -> bool:
    """Whether a column can be a physical mode: at least ``min_stable_poles`` poles, of which
    at least ``min_fully_stable`` are ``s`` (noise columns can keep frequency and shape over a
    few orders, but their damping jumps at every order), reaching the top ``column_reach`` of
    the orders (``settings.order_max`` resolved)."""
    top = settings.order_max - settings.column_reach * (settings.order_max - settings.order_min)
    return (len(group) >= settings.min_stable_poles
            and sum(p.code == "s" for p in group) >= settings.min_fully_stable
            and max(p.order for p in group) >= top)


def column_energy(group: list[Pole]) -> float:
    """Median energy of a column's poles in the impulse responses, |residue|²/(2ξω) with
    the residue norm of the pole's shape ((unit)² s)."""
    energies = [np.vdot(p.shape, p.shape).real / (4 * np.pi * p.damping_ratio * p.frequency_hz)
                for p in group]
    return float(statistics.median(energies))


def _modes_among(groups: list[list[Pole]], settings: OmaSettings) -> list[bool]:
    """Which columns are modes: ``is_mode``, at least ``min_energy`` of the strongest such
    column's energy (among those in ``energy_floor_hz``), and no larger such column within
    ``freq_tol``."""
    ok = [is_mode(g, settings) for g in groups]
    energy = [column_energy(g) if k else 0.0 for g, k in zip(groups, ok)]
    freq = [statistics.median([p.frequency_hz for p in g]) if k else 0.0
            for g, k in zip(groups, ok)]
    lo, hi = settings.energy_floor_hz or (-np.inf, np.inf)
    floor = settings.min_energy * max((e for e, f in zip(energy, freq) if lo <= f <= hi),
                                      default=0.0)
    ok = [k and e >= floor for k, e in zip(ok, energy)]
    # one mode per frequency tolerance: a column split in two keeps its larger part
    for k in range(len(groups)):           # groups come largest first
        ok[k] = ok[k] and not any(ok[j] and abs(freq[k] / freq[j] - 1) <= settings.freq_tol
                                  for j in range(k))
    return ok


def one_per_band(modes: list[Mode | None], settings: OmaSettings) -> list[Mode | None]:
    """``modes`` (of the columns, largest first; None: no mode) without those that lie within
    the half-power band of a larger one (relative distance at most the sum of their damping
    ratios) with a shape alike (MAC ≥ ``mac_min``): the poles of a heavily damped mode
    scatter over its band, and two modes that alike in frequency and shape are one to any
    data. A larger mode left out for the same reason still counts."""
    found = [(k, m) for k, m in enumerate(modes) if m is not None]
    out = list(modes)
    for k, m in found[1:]:
        if any(one_mode(m, n, settings) for j, n in found if j < k):
            out[k] = None
    return out


def one_mode(a: Mode, b: Mode, settings: OmaSettings) -> bool:
    """Whether two modes are one to any data: each within the other's half-power band
    (relative distance at most the sum of their damping ratios) with shapes alike (MAC ≥
    ``mac_min``)."""
    return (abs(a.frequency_hz / b.frequency_hz - 1) <= a.damping_ratio + b.damping_ratio
            and mac(a.shape, b.shape) >= settings.mac_min)


def followed(modes: list[Mode], poles: list[Pole], tols: list[float], min_mac: float,
             min_poles: int) -> list[Mode | None]:
    """For each of ``modes``, the mode (``mode_of``) of the poles that follow it through the
    orders of another diagram: at each order, the poles of ``poles`` within a mode's relative
    frequency tolerance (``tols``) whose shape has a MAC of at least ``min_mac`` with its own
    are given out nearest pair first, one pole per mode and one mode per pole (a mode that
    loses its nearest pole to a nearer mode takes its next one); None when fewer than
    ``min_poles`` (at least 1) follow it."""
    by_order: dict[int, list[Pole]] = {}
    for p in poles:
        by_order.setdefault(p.order, []).append(p)
    groups: list[list[Pole]] = [[] for _ in modes]
    for order in sorted(by_order):
        at = by_order[order]
        pairs = sorted((abs(p.frequency_hz / m.frequency_hz - 1), k, j)
                       for k, (m, tol) in enumerate(zip(modes, tols, strict=True))
                       for j, p in enumerate(at)
                       if abs(p.frequency_hz / m.frequency_hz - 1) <= tol
                       and mac(p.shape, m.shape) >= min_mac)
        modes_done: set[int] = set()
        poles_done: set[int] = set()
        for _, k, j in pairs:
            if k not in modes_done and j not in poles_done:
                groups[k].append(at[j])
                modes_done.add(k)
                poles_done.add(j)
    return [mode_of(g) if g and len(g) >= min_poles else None for g in groups]


def _missing_reason(target: ModeTarget, poles: tuple[Pole, ...], groups: list[list[Pole]],
                    taken: dict[int, str], modes: list[Mode | None], ok: list[bool],
                    settings: OmaSettings) -> str:
    """Why no cluster could be taken for ``target``, in words for an engineer."""
    inside = [k for k, g in enumerate(groups)
              if target.low_hz <= np.median([p.frequency_hz for p in g]) <= target.high_hz]
    big = [k for k in inside if ok[k]]
    if big and all(k in taken for k in big):
        m = modes[big[0]]
        return (f"the only stable column in {_band(target)} ({m.frequency_hz:.2f} Hz) was already "
                f"taken for '{taken[big[0]]}'")
    if big:
        m = modes[next(k for k in big if k not in taken)]
        want = "in phase" if target.shape == "in_phase" else "out of phase"
        i, j = settings.shape_channels
        positions = (settings.shape_position(i), settings.shape_position(j))
        return (f"stable column at {m.frequency_hz:.2f} Hz ({m.n_poles} poles) has a phase of "
                f"{phase_deg(m.shape, positions):.0f}° between channels {i} and {j}; {want} expected")
    if inside:
        best = max(inside, key=lambda k: len(groups[k]))
        n_s = sum(p.code == "s" for p in groups[best])
        return (f"no stable column in {_band(target)}: best had {len(groups[best])} stable poles "
                f"({n_s} of code s) up to order {max(p.order for p in groups[best])}; "
                f"{settings.min_stable_poles} ({settings.min_fully_stable}) needed, reaching the "
                f"top {settings.column_reach:.0%} of orders {settings.order_min}–"
                f"{settings.order_max}, with at least {settings.min_energy:g} of the strongest "
                "column's energy")
    if any(target.low_hz <= p.frequency_hz <= target.high_hz for p in poles):
        return (f"no stable pole (codes {', '.join(settings.column_codes)}) in {_band(target)} "
                f"at orders {settings.order_min}–{settings.order_max} (tolerances "
                f"{settings.freq_tol:.0%} frequency, {settings.damping_tol:.0%} damping, "
                f"MAC {settings.mac_min})")
    return (f"no physical pole in {_band(target)} at orders {settings.order_min}–"
            f"{settings.order_max}")


def no_mode_reason(poles: tuple[Pole, ...], settings: OmaSettings) -> str:
    """Why a diagram gave no mode at all, in words for an engineer."""
    band = f"{settings.band_hz[0]:g}–{settings.band_hz[1]:g} Hz"
    if not poles:
        return (f"no physical pole (0 < ξ < {settings.max_damping_ratio:.0%}) in {band} at any "
                "order")
    stable = [p for p in poles if p.code in settings.column_codes]
    if not stable:
        return (f"{len(poles)} physical poles in {band}, none stable (codes "
                f"{', '.join(settings.column_codes)}; tolerances {settings.freq_tol:.0%} "
                f"frequency, {settings.damping_tol:.0%} damping, MAC {settings.mac_min})")
    return (f"{len(stable)} of {len(poles)} poles in {band} are stable, but no column has "
            f"{settings.min_stable_poles} of them ({settings.min_fully_stable} of code s) reaching "
            f"the top {settings.column_reach:.0%} of the orders")


def _shape_positions(settings: OmaSettings) -> tuple[int, int] | None:
    """Positions of ``settings.shape_channels`` in a mode shape, or None."""
    if settings.shape_channels is None:
        return None
    return tuple(settings.shape_position(c) for c in settings.shape_channels)


def pick_modes(poles: tuple[Pole, ...], settings: OmaSettings
               ) -> tuple[tuple[Mode, ...], tuple[Missing, ...]]:
    """Every cluster that ``is_mode`` and has enough energy becomes a mode (with
    ``join_columns``: pieces ``joined`` first, then ``one_per_band``); each target takes, in
    the given order, the free cluster inside its band whose shape agrees, with the most poles
    and then the least relative frequency spread. Modes sorted by frequency."""
    groups = clusters(poles, settings)
    if settings.join_columns:
        groups = joined(groups, settings)
    ok = _modes_among(groups, settings)
    modes = [mode_of(g) if k else None for g, k in zip(groups, ok)]
    if settings.join_columns:
        modes = one_per_band(modes, settings)
        ok = [m is not None for m in modes]
    taken: dict[int, str] = {}
    missing: list[Missing] = []
    for target in settings.targets:
        candidates = [k for k, m in enumerate(modes)
                      if m is not None and k not in taken
                      and target.low_hz <= m.frequency_hz <= target.high_hz
                      and _shape_ok(m, target, _shape_positions(settings))]
        if candidates:
            best = min(candidates, key=lambda k: (-modes[k].n_poles,
                                                  modes[k].frequency_spread_hz
                                                  / modes[k].frequency_hz))
            taken[best] = target.name
        else:
            missing.append(Missing(target.name, target.low_hz, target.high_hz,
                                   _missing_reason(target, poles, groups, taken, modes, ok,
                                                   settings)))
    named = [replace(m, name=taken.get(k)) for k, m in enumerate(modes) if m is not None]
    return tuple(sorted(named, key=lambda m: m.frequency_hz)), tuple(missing)


def diagram(irf: np.ndarray, fs: float, s: OmaSettings
            ) -> tuple[tuple[Pole, ...], tuple[Mode, ...], tuple[Missing, ...]]:
    """LSCE of the impulse responses ``irf`` (n_lags, n_responses, n_references, from the fit
    start on) over the model orders of ``s`` (``order_max`` resolved), the coded poles and the
    modes of their stable columns."""
    return diagram_of(regression(irf, 1.0 / fs, s.order_max), s)


def diagram_of(reg: Regression, s: OmaSettings
               ) -> tuple[tuple[Pole, ...], tuple[Mode, ...], tuple[Missing, ...]]:
    """``diagram`` of a prepared LSCE regression (its Gram built for orders up to at least ``s.order_max``)."""
    return diagram_of_poles(list(poles_by_order(reg, s).values()), s)


def diagram_of_poles(per_order: list[Poles], s: OmaSettings
                     ) -> tuple[tuple[Pole, ...], tuple[Mode, ...], tuple[Missing, ...]]:
    """The coded poles and the modes of the physical poles of each order (rising)."""
    poles = coded_poles(per_order, s)
    modes, missing = pick_modes(poles, s)
    return poles, modes, missing


def poles_by_order(reg: Regression, s: OmaSettings) -> dict[int, Poles]:
    """The physical poles (``s.band_hz``, ``s.max_damping_ratio``) of every model order of
    ``s`` in a prepared LSCE regression."""
    orders = list(s.orders)
    return dict(zip(orders, physical_poles(reg, orders, s.band_hz, s.max_damping_ratio)))
