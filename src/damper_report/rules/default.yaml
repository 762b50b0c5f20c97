# damper-report rule set: the seed paper's rules.
#
# Units in this file are the paper's: frequency in Hz, damping ratio in % of critical,
# stability tolerances in %, times in s, lengths in m, accelerations in m/s².
# The damper state ε is a fraction of the nominal damping function ε10 (1.0 = as the tested
# "good" damper, 0.0 = dampers removed).
#
# Tune a copy with `extends: default.yaml` and only the keys you change (see
# example-tuned.yaml): mappings merge key by key, lists replace as a whole.
# `damper-report rules check FILE` lists every problem; `rules show FILE` prints the result.

schema: 1
name: default
description: >-
  Regression rules of the seed paper (OMA-LSCE, §6-§8): car-body bounce and pitch frequency and
  damping → state ε of the four secondary vertical dampers, under three hypotheses.
vehicle: >-
  Medellín metro MAN/Siemens motor car (ET420-like), empty (AW0), straight track, 80 km/h,
  simulated in VAMPIRE (paper §3-§4). Other vehicles need their own calibration.

# Canonical channel name → column of the recording, its role and whether it must be there.
channels:
  carbody_lead:  {column: carbody_lead,  role: carbody, required: true}   # floor over the leading bogie
  carbody_trail: {column: carbody_trail, role: carbody, required: false}  # floor over the trailing bogie
  bogie_lead:    {column: bogie_lead,    role: bogie,   required: true}   # frame near the leading axle
  axlebox_lead:  {column: axlebox_lead,  role: axlebox, required: true}   # axle box of the leading axle
  speed:         {column: speed,         role: speed,   required: false}  # vehicle speed, km/h or m/s by
                         #   its unit label (`speed [m/s]`; none = km/h): the steady stretches
  distance:      {column: distance,      role: distance, required: false} # or an odometer (m or km),
                         #   differentiated; the speed column is read when both are there

# How recordings are read and checked.
recording:
  time_column: time
  units: m/s2            # signal units when the file does not say: m/s2 or g
  all_channels: false    # true: analyse every numeric column, not only `channels`
  max_gap_s: 0.1         # empty cells (gaps) up to this length are interpolated; longer ones are refused
  min_duration_s: 120    # shortest usable record
  min_fs_factor: 4       # sample rate ≥ this × upper edge of identification.band_hz
  flat_std: 1.0e-6       # a channel with a smaller standard deviation (m/s²) is dead
  clip_fraction: 0.01    # a channel with more samples than this at its extremes is clipped

# Steady stretches of a recording with a speed (or distance) channel: the analysis uses only
# the parts where the car runs steadily, and pools their correlation functions. Stops,
# acceleration and braking are dropped. A recording without a speed channel is one stretch.
stretches:
  min_speed_kmh: 20        # slower running is dropped (weak track input in the car-body band)
  speed_tolerance_kmh: 5   # steady: every sample within ± this of the stretch's middle speed
  min_duration_s: 20       # shortest steady stretch used

# Operational modal analysis (OMA-LSCE).
identification:
  band_hz: [0.5, 3.0]    # band of interest (paper §1): low-pass and decimate to it
  decimate: true
  oversampling: 4        # decimate to about this × the upper band edge
  irf:
    method: next         # impulse responses by next (correlation functions) or rd (random decrement)
    start_s: 1.0         # first lag fitted by LSCE (s). The four wheelsets see the same track, delayed
                         #   by up to (wheelbase + bogie distance)/speed = 19 m / 22 m/s = 0.86 s at
                         #   80 km/h: only beyond that lag are the correlations free decays. With the
                         #   trip's speed known the fit starts after 2·(excitation.bogie_half_distance_m
                         #   + excitation.half_wheelbase_m)/speed when that is later (1.71 s at 40 km/h)
    length_s: 4          # length of the fitted window (s) from start_s: about 1.5 decay times
                         #   1/(ξω) of the car-body modes; longer tails add noise, bias damping low
    estimate_length_s: null  # a shorter window (s) whose fit re-estimates the modes it also finds;
                         #   null = none (the car-body window is already short)
    references: null     # reference channels (names); null = every channel
    responses: [carbody_lead, carbody_trail]  # channels whose correlations LSCE fits (those recorded;
                         #   none recorded = every channel). Axle box and bogie carry the track input,
                         #   not free decays of the car body; they stay useful as references
    rd_trigger_std: 1.0  # random decrement trigger level, in standard deviations
  orders: {min: 4, max: 40, step: 2}   # model orders of the stabilisation diagram (max is lowered to
                         #   what the impulse responses support, e.g. 16 for one channel; said in notes)
  stability:             # a pole is stable against the previous order when…
    frequency_pct: 1     # …its frequency changed by less than 1 %
    damping_pct: 5       # …its damping by less than 5 %
    mac_min: 0.98        # …and its shape has MAC ≥ 0.98
    column_codes: [s, v] # poles of these codes form the columns: s (all three stable) and v (frequency
                         #   and shape); damping alone scatters by more than 5 % between orders
  max_damping_pct: 20    # poles with more damping are not physical here
  min_stable_poles: 4    # a stable column needs at least this many poles (codes column_codes) to be a mode,
  min_fully_stable: 2    #   of which this many of code s (noise columns keep f and shape a few orders,
                         #   never their damping)
  modes:                 # car-body modes of interest (paper §5): picked in these bands
    bounce: {band_hz: [1.3, 1.8], shape: in_phase}      # φ2, both ends move together
    pitch:  {band_hz: [1.9, 2.5], shape: out_of_phase}  # φ4, the ends move in opposition
  shape_channels: [carbody_lead, carbody_trail]  # confirm the shape (skipped when one is absent)
  uncertainty:           # estimation uncertainty of every mode (delete-one-block jackknife): the record
    blocks: 10           #   in this many blocks, the identification repeated with each left out (0 = none);
    min_found_pct: 80    #   a mode found by fewer of the replicates has no known uncertainty

# Hypotheses ζ and their regression models ε(x), paper §7-§8 (coefficients as printed).
# parameter: frequency (x = Ω in Hz) | damping (x = ξ in %) | ratio (x = leading/trailing
#   car-body amplitude of the mode); form: linear ε = a·x + b | exponential ε = a·e^(b·x) |
#   power ε = a·x^b | polynomial ε = c0 + c1·x + … (coefficients: [c0, c1, …]);
# r: correlation coefficient √R² of the fit (informative; the paper gives > 0.98 for Ω and
#   > 0.96 for ξ, not per model).
# expect (optional, not in the paper; this file has none): values a hypothesis predicts for a
#   parameter it cannot invert, e.g. the bounce amplitude ratio stays ≈ 1 when all four dampers
#   wear alike: `expect: [{mode: bounce, parameter: ratio, value: 1.008, tolerance: 0.035}]`
#   (x in the same units as the models). A measured value outside value ± tolerance refuses the
#   hypothesis (it keeps its estimates and σ, is not chosen, a warning names the check); the
#   least σ decides among the others, and if all are refused there is no verdict. A parameter
#   not measured (mode not found; ratio without carbody_trail) is not checked and refuses
#   nothing (a warning says so). `calibrate` writes these from its modal table for left-out
#   models whose values are steady across ε: mean ± calibration.expect_k (3) × std of the runs.
#   A list, so a file that extends this one replaces it whole (`expect: []` clears it).
hypotheses:
  zeta1:
    description: all four secondary vertical dampers
    dampers: [1, 2, 3, 4]
    models:
      - {mode: bounce, parameter: frequency, form: linear,      a: 9.577,     b: -13.950}
      - {mode: bounce, parameter: damping,   form: exponential, a: 0.084,     b: 0.733}
      - {mode: pitch,  parameter: frequency, form: linear,      a: 8.761,     b: -18.326}
      - {mode: pitch,  parameter: damping,   form: exponential, a: 7.207e-5,  b: 4.151}
  zeta2:
    description: the two leading dampers δ1, δ2
    dampers: [1, 2]
    models:
      - {mode: bounce, parameter: frequency, form: linear,      a: 13.161,    b: -19.567}
      - {mode: bounce, parameter: damping,   form: exponential, a: 0.027,     b: 1.056}
      - {mode: pitch,  parameter: frequency, form: linear,      a: 23.326,    b: -50.240}
      - {mode: pitch,  parameter: damping,   form: exponential, a: 1.855e-4,  b: 3.773}
  zeta3:
    description: the two trailing dampers δ3, δ4
    dampers: [3, 4]
    models:
      - {mode: bounce, parameter: frequency, form: linear,      a: 13.958,    b: -20.873}
      - {mode: bounce, parameter: damping,   form: exponential, a: 0.008,     b: 1.365}
      - {mode: pitch,  parameter: frequency, form: linear,      a: 25.4316,   b: -54.825}
      - {mode: pitch,  parameter: damping,   form: exponential, a: 5.334e-4,  b: 3.279}

# Choosing the hypothesis and ε ± k·σ. The confidence is computed from k (normal: k = 2 → 95.45 %).
# method paper (paper §8): the hypothesis whose estimates agree best (least sample σ) wins and
#   ε = X̄ ± k·σ. Right for these printed coefficients, which carry no uncertainty; its σ of 2-4
#   numbers is no statistical uncertainty.
# method likelihood (rules made by calibrate): every measured parameter with its uncertainty (the
#   trip's jackknife σ and each model's calibrated `scatter`) gives the maximum-likelihood ε of each
#   hypothesis, the hypothesis by likelihood; needs `scatter` on every model and expectation.
decision:
  method: paper
  k: 2
  min_estimates: 2       # a hypothesis with fewer estimates (modes not identified) is not chosen;
                         # none left → inconclusive
  tie: first             # paper: σ within tie_tolerance: first (file order) or inconclusive
  tie_tolerance: 0.001
  epsilon_range: [0.0, 1.5]  # an ε outside: the rules were not made for this vehicle → inconclusive
  max_width: 0.4         # an interval ε ± kσ wider than this → inconclusive (too uncertain to decide)
  min_p_value: 0.001     # likelihood: the best hypothesis' χ² p-value below this → inconclusive
                         #   (the rules do not describe this car)
  min_probability: 0.9   # likelihood: name the worn pair only at this relative probability; below it
                         #   name the dampers of every hypothesis with at least 1 − this
  digits: 2              # decimals of ε in reports; actions are decided on ε so rounded

# ε thresholds (fractions of ε10) that the actions below and the fleet prognosis use, fail-safe:
# in service only when the whole interval lies at or above inspect (ε − kσ ≥ inspect: "no worn
# dampers"); replace when ε < replace; plan an inspection in between.
thresholds:
  inspect: 0.8
  replace: 0.6

# Fleet prognosis: a weighted linear trend of each car's ε over the months in the results store
# predicts the date it crosses thresholds.replace, ± decision.k σ.
prognosis:
  min_months: 3          # fewer months of history: "not enough history"
  sigma_floor: 0.05      # smallest trip σ used as a weight (a σ from 2-4 estimates can be ~0)

# Maintenance actions: every rule whose `when` holds applies, in this order. A rule naming a
# value this trip lacks (mode not found, no verdict, no comfort) does not apply.
# Names: epsilon, epsilon_low, epsilon_high, sigma, hypothesis, inconclusive,
#   rules_mismatch (no verdict because these rules do not describe the car: calibrate),
#   bounce.frequency (Hz), bounce.damping (%), pitch.frequency, pitch.damping, <mode>.ratio,
#   comfort.cc_max, comfort.cc_p95 (m/s²), comfort.nmv_z, comfort.wz, comfort.aw (m/s²),
#   comfort.bending_share (fraction), comfort.crest_factor, comfort.mtvv, comfort.vdv,
#   excitation.bounce, excitation.pitch,
#   thresholds.inspect, thresholds.replace.
# severity: ok | info | warning | alarm. Messages may use {name:.2f} and {dampers}.
actions:
  - when: inconclusive and not rules_mismatch
    action: repeat_measurement
    severity: warning
    message: "No verdict from this trip; analyse another trip of the same car."
  - when: rules_mismatch
    action: calibrate_rules
    severity: warning
    message: "No verdict: these rules do not describe this car; check its sensors and run calibrate for its vehicle type."
  - when: epsilon_low >= thresholds.inspect
    action: keep_in_service
    severity: ok
    message: "Dampers in service: ε = {epsilon:.2f} ({epsilon_low:.2f}-{epsilon_high:.2f})."
  - when: epsilon >= thresholds.replace and epsilon_low < thresholds.inspect
    action: plan_inspection
    severity: warning
    message: "Plan an inspection of dampers {dampers}: ε = {epsilon:.2f} ({epsilon_low:.2f}-{epsilon_high:.2f})."
  - when: epsilon < thresholds.replace
    action: replace_dampers
    severity: alarm
    message: "Replace dampers {dampers}: ε = {epsilon:.2f} ({epsilon_low:.2f}-{epsilon_high:.2f})."
  - when: epsilon_high - epsilon_low > 0.3
    action: confirm_estimate
    severity: info
    message: "Wide uncertainty (ε {epsilon_low:.2f}-{epsilon_high:.2f}): confirm with another trip."
  - when: comfort.cc_max >= 0.40 or comfort.nmv_z >= 3.5
    action: check_ride_comfort
    severity: warning
    message: "Ride comfort medium or worse (Cc max {comfort.cc_max:.2f} m/s², N_MV,z {comfort.nmv_z:.2f})."

# Ride-comfort checks of the car-body floor signal (EN 12299, ISO 2631, Sperling).
# Scales list grades in rising order: values below `upper` (null = no limit) get the label.
comfort:
  enabled: true
  weighting: Wb            # vertical weighting of the ISO r.m.s.: Wb (ISO 2631-4) or Wk (ISO 2631-1)
  window_s: 5.0            # EN 12299 continuous-comfort running r.m.s. window
  section_s: 300.0         # EN 12299 mean-comfort section
  bending_band_hz: [8.0, 12.0]   # car-body bending, on the Wb maximum (paper's "deficient" range)
  bending_share_limit: 0.30      # flag when this share of the weighted variance is in that band
  cc_scale:                # EN 12299 continuous comfort Cc (m/s²)
    - {upper: 0.20, label: very comfortable}
    - {upper: 0.30, label: comfortable}
    - {upper: 0.40, label: medium, severity: info}
    - {upper: null, label: uncomfortable, severity: warning}
  nmv_scale:               # EN 12299 mean comfort N_MV (vertical contribution only)
    - {upper: 1.5, label: very comfortable}
    - {upper: 2.5, label: comfortable}
    - {upper: 3.5, label: medium, severity: info}
    - {upper: 4.5, label: uncomfortable, severity: warning}
    - {upper: null, label: very uncomfortable, severity: alarm}
  sperling_scale:          # Sperling Wz, GB 5599 passenger cars
    - {upper: 2.5, label: excellent}
    - {upper: 2.75, label: good}
    - {upper: 3.0, label: acceptable, severity: info}
    - {upper: null, label: not acceptable, severity: warning}
  iso_scale:               # ISO 2631-1 Annex C comfort reactions, a_w (m/s²)
    - {upper: 0.315, label: not uncomfortable}
    - {upper: 0.63, label: a little uncomfortable}
    - {upper: 1.0, label: fairly uncomfortable, severity: info}
    - {upper: 1.6, label: uncomfortable, severity: warning}
    - {upper: 2.5, label: very uncomfortable, severity: alarm}
    - {upper: null, label: extremely uncomfortable, severity: alarm}

# Geometric filter of the track excitation: at speed V a mode at f is excited in proportion to
# |cos(π f 2a/V)| (bounce) or |sin(π f 2a/V)| (pitch), a = bogie_half_distance_m. Below
# warn_below the report warns; below refuse_below that mode is not used.
excitation:
  bogie_half_distance_m: 8.25
  half_wheelbase_m: 1.25
  warn_below: 0.5
  refuse_below: 0.3
