# An engineer's tuning of the default rules: only what differs is written here; everything else
# comes from default.yaml (mappings merge key by key, lists replace as a whole).
extends: default.yaml
name: example-tuned
description: >-
  Default rules with the ζ1 bounce-frequency model refitted on our own fleet data, an earlier
  inspection threshold and a stricter coverage factor.

hypotheses:
  zeta1:
    models:   # a list replaces the parent's list: all four models are repeated
      - {mode: bounce, parameter: frequency, form: linear,      a: 9.80,      b: -14.30, r: 0.985}
      - {mode: bounce, parameter: damping,   form: exponential, a: 0.084,     b: 0.733}
      - {mode: pitch,  parameter: frequency, form: linear,      a: 8.761,     b: -18.326}
      - {mode: pitch,  parameter: damping,   form: exponential, a: 7.207e-5,  b: 4.151}

thresholds:
  inspect: 0.85   # plan an inspection below ε = 0.85 instead of 0.8 (replace stays at 0.6)

decision:
  k: 3         # ε = X̄ ± 3σ (99.73 %)
