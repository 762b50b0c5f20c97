# Rules calibrated by damper-report 0.1.0 calibrate on 2026-12-15 from vehicle
# (samples/vehicle.yaml). Units: frequency Hz, damping %,
# ratio = leading/trailing car-body amplitude; ε is a fraction of the nominal ε10.
# A `forward` model gives the parameter as a polynomial of ε (fitted with ε exact); it
# is kept when its trend is significant, otherwise the parameter becomes an `expect`
# entry (its mean). Each `scatter` is the std of the runs about the model beyond their
# own identification σ; decision.method likelihood combines them (see the README).
# Parameters left out as models:
#   zeta1 bounce ratio: no significant trend (p = 0.57 ≥ 0.001): expect 0.9933 ± 0.071
#   zeta1 pitch damping: no significant trend (p = 0.92 ≥ 0.001): expect 3.181 ± 2.3
#   zeta1 pitch ratio: no significant trend (p = 0.7 ≥ 0.001): expect 1.001 ± 0.025
#   zeta2 bounce damping: no significant trend (p = 0.017 ≥ 0.001): expect 3.364 ± 1.8
#   zeta2 pitch damping: no significant trend (p = 0.31 ≥ 0.001): expect 3.045 ± 1.6
#   zeta3 bounce damping: no significant trend (p = 0.012 ≥ 0.001): expect 3.531 ± 1.7
#   zeta3 pitch damping: no significant trend (p = 0.34 ≥ 0.001): expect 2.951 ± 1.5
extends: default.yaml
schema: 1
name: sample-vehicle
description: Calibrated for MAN end car (paper_freq) by the virtual test of the seed paper (regenerate
  with damper-report calibrate).
vehicle: MAN end car (paper_freq)
vehicles:
- MAN end car (paper_freq)
- MAN-A

hypotheses:
  zeta1:
    description: all four secondary vertical dampers
    dampers: [1, 2, 3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: forward
      coefficients: [1.457060014, 0.1261894505, -0.02188000967]
      domain: [0.1, 1.0]
      r: 0.9672
      scatter: 0.00235
    - mode: bounce
      parameter: damping
      form: forward
      coefficients: [2.245507675, 2.012420461]
      domain: [0.1, 1.0]
      r: 0.6485
      scatter: 0.538
    - mode: pitch
      parameter: frequency
      form: forward
      coefficients: [2.07739352, 0.3183890203, -0.1478340552]
      domain: [0.1, 1.0]
      r: 0.9916
      scatter: 0.00301
    expect:
    - {mode: bounce, parameter: ratio, value: 0.9933, tolerance: 0.071, scatter: 0.00718}
    - {mode: pitch, parameter: damping, value: 3.1806, tolerance: 2.3, scatter: 0.61}
    - {mode: pitch, parameter: ratio, value: 1.0014, tolerance: 0.025, scatter: 0.00302}
  zeta2:
    description: the two leading dampers δ1, δ2
    dampers: [1, 2]
    models:
    - mode: bounce
      parameter: frequency
      form: forward
      coefficients: [1.509255422, 0.05219997609]
      domain: [0.1, 1.0]
      r: 0.8895
      scatter: 0.00407
    - mode: bounce
      parameter: ratio
      form: forward
      coefficients: [1.319285764, -0.560814561, 0.2270777178]
      domain: [0.1, 1.0]
      r: 0.9507
      scatter: 0.0159
    - mode: pitch
      parameter: frequency
      form: forward
      coefficients: [2.172308845, 0.1307617699, -0.05115961183]
      domain: [0.1, 1.0]
      r: 0.9681
      scatter: 0.00354
    - mode: pitch
      parameter: ratio
      form: forward
      coefficients: [0.8577152862, 0.2721263411, -0.1321148291]
      domain: [0.1, 1.0]
      r: 0.9894
      scatter: 0.00389
    expect:
    - {mode: bounce, parameter: damping, value: 3.3639, tolerance: 1.8, scatter: 0.29}
    - {mode: pitch, parameter: damping, value: 3.045, tolerance: 1.6, scatter: 0.455}
  zeta3:
    description: the two trailing dampers δ3, δ4
    dampers: [3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: forward
      coefficients: [1.502687912, 0.08415991352, -0.02856652769]
      domain: [0.1, 1.0]
      r: 0.9124
      scatter: 0.00429
    - mode: bounce
      parameter: ratio
      form: forward
      coefficients: [0.7726763787, 0.3247537463, -0.08765888683]
      domain: [0.1, 1.0]
      r: 0.9088
      scatter: 0.0156
    - mode: pitch
      parameter: frequency
      form: forward
      coefficients: [2.164329563, 0.1639525691, -0.07968443088]
      domain: [0.1, 1.0]
      r: 0.9562
      scatter: 0.00351
    - mode: pitch
      parameter: ratio
      form: forward
      coefficients: [1.151994737, -0.2897328441, 0.138053325]
      domain: [0.1, 1.0]
      r: 0.994
      scatter: 0.00406
    expect:
    - {mode: bounce, parameter: damping, value: 3.5309, tolerance: 1.7, scatter: 0.398}
    - {mode: pitch, parameter: damping, value: 2.9509, tolerance: 1.5, scatter: 0.291}

decision:
  method: likelihood
  epsilon_range: [0.0, 1.2]

provenance:
  tool: damper-report 0.1.0 calibrate
  date: '2026-12-15'
  source: vehicle
  inputs: [samples/vehicle.yaml]
  inputs_sha256: [4a0fd620c0bec764d60e76d6b3626a7958d7e0fa72713b970e129156827f26fa]
  speed_kmh: null
  speeds_kmh: [70.0, 80.0, 90.0]
  track: erri_low
  seeds: [1, 2, 3]
  minutes: 10.0
  epsilons: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  min_r: 0.96
  fits:
  - {hypothesis: zeta1, mode: bounce, parameter: frequency, form: forward, r: 0.9672, n: 30, used: true,
    note: trend p = 6e-18, rms_epsilon: 0.0778, scatter: 0.00235, id_sigma: 0.00729, expect: null}
  - {hypothesis: zeta1, mode: bounce, parameter: damping, form: forward, r: 0.6485, n: 30, used: true,
    note: trend p = 0.0001, rms_epsilon: 0.3371, scatter: 0.538, id_sigma: 0.782, expect: null}
  - hypothesis: zeta1
    mode: bounce
    parameter: ratio
    form: forward
    r: 0.1088
    n: 30
    used: false
    note: 'no significant trend (p = 0.57 ≥ 0.001): expect 0.9933 ± 0.071'
    rms_epsilon: 2.6245
    scatter: 0.0102
    id_sigma: 0.0393
    expect: {mode: bounce, parameter: ratio, value: 0.9933, tolerance: 0.071, scatter: 0.00718}
  - {hypothesis: zeta1, mode: pitch, parameter: frequency, form: forward, r: 0.9916, n: 23, used: true,
    note: trend p = 6e-14, rms_epsilon: 0.0632, scatter: 0.00301, id_sigma: 0.00834, expect: null}
  - hypothesis: zeta1
    mode: pitch
    parameter: damping
    form: forward
    r: 0.0221
    n: 23
    used: false
    note: 'no significant trend (p = 0.92 ≥ 0.001): expect 3.181 ± 2.3'
    rms_epsilon: 13.2771
    scatter: 0.656
    id_sigma: 0.574
    expect: {mode: pitch, parameter: damping, value: 3.1806, tolerance: 2.3, scatter: 0.61}
  - hypothesis: zeta1
    mode: pitch
    parameter: ratio
    form: forward
    r: 0.0858
    n: 23
    used: false
    note: 'no significant trend (p = 0.7 ≥ 0.001): expect 1.001 ± 0.025'
    rms_epsilon: 3.4171
    scatter: 0.00427
    id_sigma: 0.0145
    expect: {mode: pitch, parameter: ratio, value: 1.0014, tolerance: 0.025, scatter: 0.00302}
  - {hypothesis: zeta2, mode: bounce, parameter: frequency, form: forward, r: 0.8895, n: 30, used: true,
    note: trend p = 5e-11, rms_epsilon: 0.1475, scatter: 0.00407, id_sigma: 0.00921, expect: null}
  - hypothesis: zeta2
    mode: bounce
    parameter: damping
    form: forward
    r: 0.4313
    n: 30
    used: false
    note: 'no significant trend (p = 0.017 ≥ 0.001): expect 3.364 ± 1.8'
    rms_epsilon: 0.6008
    scatter: 0.27
    id_sigma: 0.577
    expect: {mode: bounce, parameter: damping, value: 3.3639, tolerance: 1.8, scatter: 0.29}
  - {hypothesis: zeta2, mode: bounce, parameter: ratio, form: forward, r: 0.9507, n: 30, used: true, note: trend
      p = 4e-14, rms_epsilon: 0.1544, scatter: 0.0159, id_sigma: 0.0361, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: frequency, form: forward, r: 0.9681, n: 20, used: true,
    note: trend p = 8e-11, rms_epsilon: 0.0976, scatter: 0.00354, id_sigma: 0.00915, expect: null}
  - hypothesis: zeta2
    mode: pitch
    parameter: damping
    form: forward
    r: 0.2409
    n: 20
    used: false
    note: 'no significant trend (p = 0.31 ≥ 0.001): expect 3.045 ± 1.6'
    rms_epsilon: 1.1573
    scatter: 0.463
    id_sigma: 0.399
    expect: {mode: pitch, parameter: damping, value: 3.045, tolerance: 1.6, scatter: 0.455}
  - {hypothesis: zeta2, mode: pitch, parameter: ratio, form: forward, r: 0.9894, n: 20, used: true, note: trend
      p = 4e-11, rms_epsilon: 0.0729, scatter: 0.00389, id_sigma: 0.00967, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: frequency, form: forward, r: 0.9124, n: 30, used: true,
    note: trend p = 8e-12, rms_epsilon: 0.1612, scatter: 0.00429, id_sigma: 0.00728, expect: null}
  - hypothesis: zeta3
    mode: bounce
    parameter: damping
    form: forward
    r: 0.4512
    n: 30
    used: false
    note: 'no significant trend (p = 0.012 ≥ 0.001): expect 3.531 ± 1.7'
    rms_epsilon: 0.5682
    scatter: 0.311
    id_sigma: 0.57
    expect: {mode: bounce, parameter: damping, value: 3.5309, tolerance: 1.7, scatter: 0.398}
  - {hypothesis: zeta3, mode: bounce, parameter: ratio, form: forward, r: 0.9088, n: 30, used: true, note: trend
      p = 7e-12, rms_epsilon: 0.1617, scatter: 0.0156, id_sigma: 0.0397, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: frequency, form: forward, r: 0.9562, n: 20, used: true,
    note: trend p = 6e-09, rms_epsilon: 0.4196, scatter: 0.00351, id_sigma: 0.00853, expect: null}
  - hypothesis: zeta3
    mode: pitch
    parameter: damping
    form: forward
    r: 0.226
    n: 20
    used: false
    note: 'no significant trend (p = 0.34 ≥ 0.001): expect 2.951 ± 1.5'
    rms_epsilon: 1.2381
    scatter: 0.302
    id_sigma: 0.57
    expect: {mode: pitch, parameter: damping, value: 2.9509, tolerance: 1.5, scatter: 0.291}
  - {hypothesis: zeta3, mode: pitch, parameter: ratio, form: forward, r: 0.994, n: 20, used: true, note: trend
      p = 9e-12, rms_epsilon: 0.0516, scatter: 0.00406, id_sigma: 0.0105, expect: null}
