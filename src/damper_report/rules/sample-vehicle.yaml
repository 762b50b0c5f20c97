# Rules calibrated by damper-report 0.1.0 calibrate on 2026-12-13 from vehicle
# (samples/vehicle.yaml). Units: frequency Hz, damping %,
# ratio = leading/trailing car-body amplitude; ε is a fraction of the nominal ε10.
# Every model's r is √R² of ε; models with |r| < 0.96 are left out;
# those steady across ε become `expect` entries (value ± tolerance; outside → refused):
#   zeta1 bounce damping: |R| 0.670 < 0.96: left out; not steady (state means std 0.94 > runs std 0.228): no expectation
#   zeta1 bounce ratio: |R| 0.353 < 0.96: left out; steady: expect 1.008 ± 0.035
#   zeta1 pitch damping: |R| 0.032 < 0.96: left out; not steady (state means std 0.786 > runs std 0.239): no expectation
#   zeta1 pitch ratio: |R| 0.417 < 0.96: left out; steady: expect 0.9992 ± 0.021
#   zeta2 bounce damping: |R| 0.635 < 0.96: left out; not steady (state means std 0.507 > runs std 0.252): no expectation
#   zeta2 pitch damping: |R| 0.134 < 0.96: left out; not steady (state means std 0.33 > runs std 0.242): no expectation
#   zeta3 bounce damping: |R| 0.637 < 0.96: left out; not steady (state means std 0.508 > runs std 0.251): no expectation
#   zeta3 pitch damping: |R| 0.137 < 0.96: left out; not steady (state means std 0.333 > runs std 0.241): no expectation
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
      coefficients: [66.26564768, -95.99853532, 34.69789467]
      domain: [1.383348129, 1.651146434]
      r: 0.9966
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [140.7665063, -134.3133757, 32.07069178]
      domain: [2.094020557, 2.393888343]
      r: 0.9886
    expect:
    - {mode: bounce, parameter: ratio, value: 1.0083, tolerance: 0.035}
    - {mode: pitch, parameter: ratio, value: 0.9992, tolerance: 0.021}
  zeta2:
    description: the two leading dampers δ1, δ2
    dampers: [1, 2]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [325.0553638, -439.050738, 148.2537231]
      domain: [1.480741019, 1.611962729]
      r: 0.9968
    - mode: bounce
      parameter: ratio
      form: polynomial
      coefficients: [10.65589482, -14.74261395, 5.074876014]
      domain: [0.7524826908, 1.452509767]
      r: 0.9953
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [738.4757138, -677.6202582, 155.4744697]
      domain: [2.179201059, 2.319020945]
      r: 0.9893
    - {mode: pitch, parameter: ratio, form: power, a: 0.9959731358, b: 17.18663675, r: 0.9942}
    expect: []
  zeta3:
    description: the two trailing dampers δ3, δ4
    dampers: [3, 4]
    models:
    - mode: bounce
      parameter: frequency
      form: polynomial
      coefficients: [312.3476763, -422.533879, 142.8883873]
      domain: [1.478545202, 1.612054799]
      r: 0.997
    - mode: bounce
      parameter: ratio
      form: polynomial
      coefficients: [2.386264056, -8.439019399, 6.986465769]
      domain: [0.6039548233, 1.203724795]
      r: 0.9976
    - mode: pitch
      parameter: frequency
      form: polynomial
      coefficients: [742.5934345, -681.3834457, 156.3340199]
      domain: [2.179255181, 2.318774733]
      r: 0.9899
    - {mode: pitch, parameter: ratio, form: power, a: 0.9356650924, b: -16.90101838, r: 0.9893}
    expect: []

provenance:
  tool: damper-report 0.1.0 calibrate
  date: '2026-12-13'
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
  - {hypothesis: zeta1, mode: bounce, parameter: frequency, form: polynomial, r: 0.9966, n: 30, used: true,
    note: '', rms_epsilon: 0.028, expect: null}
  - {hypothesis: zeta1, mode: bounce, parameter: damping, form: linear, r: 0.6699, n: 30, used: false,
    note: '|R| 0.670 < 0.96: left out; not steady (state means std 0.94 > runs std 0.228): no expectation',
    rms_epsilon: 0.217, expect: null}
  - hypothesis: zeta1
    mode: bounce
    parameter: ratio
    form: linear
    r: 0.353
    n: 30
    used: false
    note: '|R| 0.353 < 0.96: left out; steady: expect 1.008 ± 0.035'
    rms_epsilon: 0.3582
    expect: {mode: bounce, parameter: ratio, value: 1.0083, tolerance: 0.035}
  - {hypothesis: zeta1, mode: pitch, parameter: frequency, form: polynomial, r: 0.9886, n: 30, used: true,
    note: '', rms_epsilon: 0.0531, expect: null}
  - {hypothesis: zeta1, mode: pitch, parameter: damping, form: linear, r: 0.0316, n: 30, used: false,
    note: '|R| 0.032 < 0.96: left out; not steady (state means std 0.786 > runs std 0.239): no expectation',
    rms_epsilon: 0.2871, expect: null}
  - hypothesis: zeta1
    mode: pitch
    parameter: ratio
    form: linear
    r: 0.4166
    n: 30
    used: false
    note: '|R| 0.417 < 0.96: left out; steady: expect 0.9992 ± 0.021'
    rms_epsilon: 0.4219
    expect: {mode: pitch, parameter: ratio, value: 0.9992, tolerance: 0.021}
  - {hypothesis: zeta2, mode: bounce, parameter: frequency, form: polynomial, r: 0.9968, n: 30, used: true,
    note: '', rms_epsilon: 0.0354, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: damping, form: linear, r: 0.6347, n: 30, used: false,
    note: '|R| 0.635 < 0.96: left out; not steady (state means std 0.507 > runs std 0.252): no expectation',
    rms_epsilon: 0.2352, expect: null}
  - {hypothesis: zeta2, mode: bounce, parameter: ratio, form: polynomial, r: 0.9953, n: 30, used: true,
    note: '', rms_epsilon: 0.058, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: frequency, form: polynomial, r: 0.9893, n: 30, used: true,
    note: '', rms_epsilon: 0.0797, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: damping, form: linear, r: 0.1344, n: 30, used: false,
    note: '|R| 0.134 < 0.96: left out; not steady (state means std 0.33 > runs std 0.242): no expectation',
    rms_epsilon: 0.2857, expect: null}
  - {hypothesis: zeta2, mode: pitch, parameter: ratio, form: power, r: 0.9942, n: 30, used: true, note: '',
    rms_epsilon: 0.085, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: frequency, form: polynomial, r: 0.997, n: 30, used: true,
    note: '', rms_epsilon: 0.0327, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: damping, form: linear, r: 0.6368, n: 30, used: false,
    note: '|R| 0.637 < 0.96: left out; not steady (state means std 0.508 > runs std 0.251): no expectation',
    rms_epsilon: 0.2347, expect: null}
  - {hypothesis: zeta3, mode: bounce, parameter: ratio, form: polynomial, r: 0.9976, n: 30, used: true,
    note: '', rms_epsilon: 0.0653, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: frequency, form: polynomial, r: 0.9899, n: 30, used: true,
    note: '', rms_epsilon: 0.079, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: damping, form: linear, r: 0.1374, n: 30, used: false,
    note: '|R| 0.137 < 0.96: left out; not steady (state means std 0.333 > runs std 0.241): no expectation',
    rms_epsilon: 0.2856, expect: null}
  - {hypothesis: zeta3, mode: pitch, parameter: ratio, form: power, r: 0.9893, n: 30, used: true, note: '',
    rms_epsilon: 0.0924, expect: null}
