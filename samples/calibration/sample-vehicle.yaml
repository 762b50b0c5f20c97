# Rules calibrated by damper-report 0.1.0 calibrate on 2026-12-15 from vehicle
# (samples/vehicle.yaml). Units: frequency Hz, damping %,
# ratio = leading/trailing car-body amplitude; ε is a fraction of the nominal ε10.
# Every model's r is √R² of ε; models with |r| < 0.96 are left out;
# those steady across ε become `expect` entries (value ± tolerance; outside → refused):
#   zeta1 bounce damping: |R| 0.810 < 0.96: left out; not steady (state means std 0.795 > runs std 0.243): no expectation
#   zeta1 bounce ratio: |R| 0.377 < 0.96: left out; steady: expect 0.9893 ± 0.031
#   zeta1 pitch damping: |R| 0.055 < 0.96: left out; not steady (state means std 0.601 > runs std 0.446): no expectation
#   zeta1 pitch ratio: |R| 0.619 < 0.96: left out; steady: expect 1.003 ± 0.017
#   zeta2 bounce damping: |R| 0.837 < 0.96: left out; not steady (state means std 0.539 > runs std 0.205): no expectation
#   zeta2 pitch damping: |R| 0.061 < 0.96: left out; steady: expect 2.852 ± 1.3
#   zeta3 bounce damping: |R| 0.833 < 0.96: left out; not steady (state means std 0.536 > runs std 0.203): no expectation
#   zeta3 pitch damping: |R| 0.071 < 0.96: left out; steady: expect 2.839 ± 1.3
extends: default.yaml
schema: 1
name: sample-vehicle
description: Calibrated for MAN end car (paper_freq) by the virtual test of the seed paper (regenerate
  with damper-report calibrate).
vehicle: MAN end car (paper_freq)

hypotheses:
  zeta1:
    description: all four secondary vertical dampers
    dampers: [1, 2, 3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [107.2929233, -152.1666996, 53.91171712]
      domain: [1.411258144, 1.629874346]
      r: 0.9985
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [175.6067838, -166.9099585, 39.69120429]
      domain: [2.102606377, 2.378376326]
      r: 0.9915
    expect:
    - {mode: bounce, parameter: ratio, value: 0.9893, tolerance: 0.031}
    - {mode: pitch, parameter: ratio, value: 1.0026, tolerance: 0.017}
  zeta2:
    description: the two leading dampers δ1, δ2
    dampers: [1, 2]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [307.5133171, -422.1552746, 144.7510001]
      domain: [1.458211945, 1.590868865]
      r: 0.9977
    - mode: bounce
      parameter: ratio
      form: polynomial
      coefficients: [16.52328466, -25.51979576, 9.918505968]
      domain: [0.7502908095, 1.286473782]
      r: 0.9958
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [844.3398358, -775.5301432, 178.1095979]
      domain: [2.177114969, 2.306930663]
      r: 0.9936
    - {mode: pitch, parameter: ratio, form: exponential, a: 1.397175122e-08, b: 18.0157887, r: 0.9954}
    expect:
    - {mode: pitch, parameter: damping, value: 2.8521, tolerance: 1.3}
  zeta3:
    description: the two trailing dampers δ3, δ4
    dampers: [3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [369.561787, -503.0779216, 171.132176]
      domain: [1.46985194, 1.591169364]
      r: 0.9975
    - mode: bounce
      parameter: ratio
      form: polynomial
      coefficients: [0.2650426978, -3.604871099, 4.340335707]
      domain: [0.4152756079, 1.197081106]
      r: 0.9973
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [865.9911285, -795.1002174, 182.530965]
      domain: [2.177987218, 2.306833144]
      r: 0.9936
    - {mode: pitch, parameter: ratio, form: exponential, a: 12861410.83, b: -16.35430015, r: 0.9955}
    expect:
    - {mode: pitch, parameter: damping, value: 2.8394, tolerance: 1.3}

provenance:
  tool: damper-report 0.1.0 calibrate
  date: '2026-12-15'
  source: vehicle
  inputs: [samples/vehicle.yaml]
  inputs_sha256: [4a0fd620c0bec764d60e76d6b3626a7958d7e0fa72713b970e129156827f26fa]
  speed_kmh: 80.0
  track: erri_low
  seeds: [1, 2, 3]
  minutes: 10.0
  epsilons: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
  min_r: 0.96
  fits:
  - {hypothesis: zeta1, mode: bounce, parameter: frequency, form: polynomial, r: 0.9985, n: 30, used: true,
    note: '', rms_epsilon: 0.0618, expect: null}
  - {hypothesis: zeta1, mode: bounce, parameter: damping, form: exponential, r: 0.8101, n: 30, used: false,
    note: '|R| 0.810 < 0.96: left out; not steady (state means std 0.795 > runs std 0.243): no expectation',
    rms_epsilon: 0.1946, expect: null}
  - hypothesis: zeta1
    mode: bounce
    parameter: ratio
    form: linear
    r: 0.377
    n: 30
    used: false
    note: '|R| 0.377 < 0.96: left out; steady: expect 0.9893 ± 0.031'
    rms_epsilon: 0.2874
    expect: {mode: bounce, parameter: ratio, value: 0.9893, tolerance: 0.031}
  - {hypothesis: zeta1, mode: pitch, parameter: frequency, form: polynomial, r: 0.9915, n: 30, used: true,
    note: '', rms_epsilon: 0.0538, expect: null}
  - {hypothesis: zeta1, mode: pitch, parameter: damping, form: linear, r: 0.055, n: 30, used: false, note: '|R|
      0.055 < 0.96: left out; not steady (state means std 0.601 > runs std 0.446): no expectation', rms_epsilon: 0.287,
    expect: null}
  - hypothesis: zeta1
    mode: pitch
    parameter: ratio
    form: linear
    r: 0.6192
    n: 30
    used: false
    note: '|R| 0.619 < 0.96: left out; steady: expect 1.003 ± 0.017'
    rms_epsilon: 0.5083
    expect: {mode: pitch, parameter: ratio, value: 1.0026, tolerance: 0.017}
  - {hypothesis: zeta2, mode: bounce, parameter: frequency, form: polynomial, r: 0.9977, n: 30, used: true,
    note: '', rms_epsilon: 0.119, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: damping, form: exponential, r: 0.837, n: 30, used: false,
    note: '|R| 0.837 < 0.96: left out; not steady (state means std 0.539 > runs std 0.205): no expectation',
    rms_epsilon: 0.1988, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: ratio, form: polynomial, r: 0.9958, n: 30, used: true,
    note: '', rms_epsilon: 0.0332, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: frequency, form: polynomial, r: 0.9936, n: 30, used: true,
    note: '', rms_epsilon: 0.0835, expect: null}
  - hypothesis: zeta2
    mode: pitch
    parameter: damping
    form: linear
    r: 0.0607
    n: 30
    used: false
    note: '|R| 0.061 < 0.96: left out; steady: expect 2.852 ± 1.3'
    rms_epsilon: 0.2875
    expect: {mode: pitch, parameter: damping, value: 2.8521, tolerance: 1.3}
  - {hypothesis: zeta2, mode: pitch, parameter: ratio, form: exponential, r: 0.9954, n: 30, used: true,
    note: '', rms_epsilon: 0.0468, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: frequency, form: polynomial, r: 0.9975, n: 30, used: true,
    note: '', rms_epsilon: 0.117, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: damping, form: exponential, r: 0.8329, n: 30, used: false,
    note: '|R| 0.833 < 0.96: left out; not steady (state means std 0.536 > runs std 0.203): no expectation',
    rms_epsilon: 0.2001, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: ratio, form: polynomial, r: 0.9973, n: 30, used: true,
    note: '', rms_epsilon: 0.026, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: frequency, form: polynomial, r: 0.9936, n: 30, used: true,
    note: '', rms_epsilon: 0.084, expect: null}
  - hypothesis: zeta3
    mode: pitch
    parameter: damping
    form: linear
    r: 0.0713
    n: 30
    used: false
    note: '|R| 0.071 < 0.96: left out; steady: expect 2.839 ± 1.3'
    rms_epsilon: 0.2877
    expect: {mode: pitch, parameter: damping, value: 2.8394, tolerance: 1.3}
  - {hypothesis: zeta3, mode: pitch, parameter: ratio, form: exponential, r: 0.9955, n: 30, used: true,
    note: '', rms_epsilon: 0.0467, expect: null}
