fdd: 1
kind: diagnoser
name: motor_diagnoser
description: >-
  The complete induction-motor diagnoser of thesis section 6.2: event generator (Table 6.1), detector
  (6.2.1), the six places of Table 6.4 and both diagnoser kinds. FDES: the Appendix B FDES winding and
  bearing rule bases run recurrently (places fed back as rule inputs) plus the motor-failure column of
  Table 6.2 as an event table; or the event transition matrices of section 6.2.4 (--form transitions).
  FDEDS: the Appendix B FDEDS rule bases and Table 6.3, integrated with the sample time.
source: thesis sections 6.2.1-6.2.4, Tables 6.1-6.4, Appendix B; see docs/diagnose.md
sources:
  - name: speed_residual
    column: r.speed
    nominal: 0.0095
    magnitude: true
    description: >-
      speed residual from 'fdd residuals specs/induction_motor.yaml' (already divided by the plant's
      nominal speed); its magnitude, scaled so that 0.95 % is 'big' (the labels and rule bases are
      magnitudes on [0, 1]); calibrated on Scenarios I-III, see docs/diagnose.md
    labels:
        - {name: ZR, mf: trimf, params: [-0.333333, 0, 0.333333]}
        - {name: SR, mf: trimf, params: [0, 0.333333, 0.666667]}
        - {name: MR, mf: trimf, params: [0.333333, 0.666667, 1]}
        - {name: BR, mf: trimf, params: [0.666667, 1, 1.333333]}
  - name: current_residual
    columns: [r.ia, r.ib, r.ic]
    combine: rms
    nominal: 0.17
    magnitude: true
    description: RMS of the three phase-current residuals, scaled so that 17 % of nominal is 'big'
    labels:
        - {name: ZR, mf: trimf, params: [-0.333333, 0, 0.333333]}
        - {name: SR, mf: trimf, params: [0, 0.333333, 0.666667]}
        - {name: MR, mf: trimf, params: [0.333333, 0.666667, 1]}
        - {name: BR, mf: trimf, params: [0.666667, 1, 1.333333]}
  - name: speed_residual_w
    column: r.speed
    nominal: 0.2
    magnitude: true
    description: >-
      the speed residual as the winding rule bases read it (Appendix B tables 1 and 2 isolate the
      winding only while the speed residual is 'zero'): the same column scaled so that 20 % is 'big',
      so the combined fault's 3.2 % stays mostly 'zero'; calibrated on Scenarios I-III, see
      docs/diagnose.md
  - name: current_residual_b
    columns: [r.ia, r.ib, r.ic]
    combine: rms
    nominal: 0.6
    magnitude: true
    description: >-
      the current residual as the bearing rule bases read them (Appendix B tables 3 and 4 have no rule
      for a medium or big current): the same RMS scaled so that 60 % is 'big', so the combined fault's
      34 % stays 'small'; calibrated on Scenarios I-III, see docs/diagnose.md
events:
  tnorm: product
  sources: [speed_residual, current_residual]
  names: [e, f, g, h, i, j, k, l, m, n, o, p, r, s, t, u]
detector:
  combine: any
  latch: true
  residuals:
    speed_residual: {threshold: 0.1, persistence: 20, hysteresis: 0.05}
    current_residual: {threshold: 0.1, persistence: 20, hysteresis: 0.05}
places:
  - {name: zero_motor, initial: 1, description: 'place 1: zero motor failure'}
  - {name: zero_bearing, initial: 1, description: 'place 2: zero bearing failure'}
  - {name: zero_winding, initial: 1, description: 'place 3: zero winding failure'}
  - {name: motor, initial: 0, threshold: 0.55, description: 'place 4: motor failure', faults: [Tdamp, xM, Rs, xLS]}
  - {name: bearing, initial: 0, threshold: 0.55, description: 'place 5: bearing failure', faults: [Tdamp]}
  - {name: winding, initial: 0, threshold: 0.55, description: 'place 6: winding failure', faults: [xM, Rs, xLS]}
fdes:
  rules:
    - {file: motor_winding.yaml, system: fdes, inputs: {speed_residual: speed_residual_w}}
    - {file: motor_bearing.yaml, system: fdes, inputs: {current_residual: current_residual_b}}
  tables:
    - place: motor
      terms:
        - {name: ZF, mf: trimf, params: [-0.2, 0, 0.2]}
        - {name: VSF, mf: trimf, params: [0, 0.2, 0.4]}
        - {name: SF, mf: trimf, params: [0.2, 0.4, 0.6]}
        - {name: MF, mf: trimf, params: [0.4, 0.6, 0.8]}
        - {name: BF, mf: trimf, params: [0.6, 0.8, 1]}
        - {name: VBF, mf: trimf, params: [0.8, 1, 1.2]}
      rules: {e: ZF, f: ZF, g: SF, h: SF, i: ZF, j: SF, k: MF, l: MF, m: SF, n: MF, o: BF, p: BF, r: BF, s: BF, t: BF, u: BF}
    - place: zero_motor
      terms:
        - {name: ZF, mf: trimf, params: [-0.2, 0, 0.2]}
        - {name: VSF, mf: trimf, params: [0, 0.2, 0.4]}
        - {name: SF, mf: trimf, params: [0.2, 0.4, 0.6]}
        - {name: MF, mf: trimf, params: [0.4, 0.6, 0.8]}
        - {name: BF, mf: trimf, params: [0.6, 0.8, 1]}
        - {name: VBF, mf: trimf, params: [0.8, 1, 1.2]}
      rules: {e: VBF, f: VBF, g: MF, h: MF, i: VBF, j: MF, k: SF, l: SF, m: MF, n: SF, o: VSF, p: VSF, r: VSF, s: VSF, t: VSF, u: VSF}
  transitions:
    composition: max-min
    events:
      e: [[1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0]]
      f: [[1, 0.8, 1, 0, 0.2, 0], [1, 0.8, 1, 0, 0.2, 0], [1, 0.8, 1, 0, 0.2, 0], [1, 0.8, 1, 0, 0.2, 0], [1, 0.8, 1, 0, 0.2, 0], [1, 0.8, 1, 0, 0.2, 0]]
      g: [[0.6, 0.6, 1, 0.4, 0.4, 0], [0.6, 0.6, 1, 0.4, 0.4, 0], [0.6, 0.6, 1, 0.4, 0.4, 0], [0.6, 0.6, 1, 0.4, 0.4, 0], [0.6, 0.6, 1, 0.4, 0.4, 0], [0.6, 0.6, 1, 0.4, 0.4, 0]]
      h: [[0.6, 0.4, 1, 0.4, 0.6, 0], [0.6, 0.4, 1, 0.4, 0.6, 0], [0.6, 0.4, 1, 0.4, 0.6, 0], [0.6, 0.4, 1, 0.4, 0.6, 0], [0.6, 0.4, 1, 0.4, 0.6, 0], [0.6, 0.4, 1, 0.4, 0.6, 0]]
      i: [[1, 1, 0.8, 0, 0, 0.2], [1, 1, 0.8, 0, 0, 0.2], [1, 1, 0.8, 0, 0, 0.2], [1, 1, 0.8, 0, 0, 0.2], [1, 1, 0.8, 0, 0, 0.2], [1, 1, 0.8, 0, 0, 0.2]]
      j: [[0.6, 0.6, 0.8, 0.4, 0.4, 0.2], [0.6, 0.6, 0.8, 0.4, 0.4, 0.2], [0.6, 0.6, 0.8, 0.4, 0.4, 0.2], [0.6, 0.6, 0.8, 0.4, 0.4, 0.2], [0.6, 0.6, 0.8, 0.4, 0.4, 0.2], [0.6, 0.6, 0.8, 0.4, 0.4, 0.2]]
      k: [[0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4]]
      l: [[0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4], [0.4, 0.4, 0.6, 0.6, 0.6, 0.4]]
      m: [[0.6, 1, 0.6, 0.4, 0, 0.4], [0.6, 1, 0.6, 0.4, 0, 0.4], [0.6, 1, 0.6, 0.4, 0, 0.4], [0.6, 1, 0.6, 0.4, 0, 0.4], [0.6, 1, 0.6, 0.4, 0, 0.4], [0.6, 1, 0.6, 0.4, 0, 0.4]]
      n: [[0.4, 0.6, 0.4, 0.6, 0.4, 0.6], [0.4, 0.6, 0.4, 0.6, 0.4, 0.6], [0.4, 0.6, 0.4, 0.6, 0.4, 0.6], [0.4, 0.6, 0.4, 0.6, 0.4, 0.6], [0.4, 0.6, 0.4, 0.6, 0.4, 0.6], [0.4, 0.6, 0.4, 0.6, 0.4, 0.6]]
      o: [[0.2, 0.2, 0.4, 0.8, 0.8, 0.6], [0.2, 0.2, 0.4, 0.8, 0.8, 0.6], [0.2, 0.2, 0.4, 0.8, 0.8, 0.6], [0.2, 0.2, 0.4, 0.8, 0.8, 0.6], [0.2, 0.2, 0.4, 0.8, 0.8, 0.6], [0.2, 0.2, 0.4, 0.8, 0.8, 0.6]]
      p: [[0.2, 0, 0.4, 0.8, 1, 0.6], [0.2, 0, 0.4, 0.8, 1, 0.6], [0.2, 0, 0.4, 0.8, 1, 0.6], [0.2, 0, 0.4, 0.8, 1, 0.6], [0.2, 0, 0.4, 0.8, 1, 0.6], [0.2, 0, 0.4, 0.8, 1, 0.6]]
      r: [[0.2, 1, 0.2, 0.8, 0, 0.8], [0.2, 1, 0.2, 0.8, 0, 0.8], [0.2, 1, 0.2, 0.8, 0, 0.8], [0.2, 1, 0.2, 0.8, 0, 0.8], [0.2, 1, 0.2, 0.8, 0, 0.8], [0.2, 1, 0.2, 0.8, 0, 0.8]]
      s: [[0.2, 0.6, 0.2, 0.8, 0.4, 0.8], [0.2, 0.6, 0.2, 0.8, 0.4, 0.8], [0.2, 0.6, 0.2, 0.8, 0.4, 0.8], [0.2, 0.6, 0.2, 0.8, 0.4, 0.8], [0.2, 0.6, 0.2, 0.8, 0.4, 0.8], [0.2, 0.6, 0.2, 0.8, 0.4, 0.8]]
      t: [[0.2, 0.2, 0.2, 0.8, 0.8, 0.8], [0.2, 0.2, 0.2, 0.8, 0.8, 0.8], [0.2, 0.2, 0.2, 0.8, 0.8, 0.8], [0.2, 0.2, 0.2, 0.8, 0.8, 0.8], [0.2, 0.2, 0.2, 0.8, 0.8, 0.8], [0.2, 0.2, 0.2, 0.8, 0.8, 0.8]]
      u: [[0.2, 0, 0, 0.8, 1, 1], [0.2, 0, 0, 0.8, 1, 1], [0.2, 0, 0, 0.8, 1, 1], [0.2, 0, 0, 0.8, 1, 1], [0.2, 0, 0, 0.8, 1, 1], [0.2, 0, 0, 0.8, 1, 1]]
fdeds:
  gain: 4
  rules:
    - {file: motor_winding.yaml, system: fdeds}
    - {file: motor_bearing.yaml, system: fdeds}
  tables:
    - place: motor
      range: [-1, 1]
      terms:
        - {name: ZCF, mf: trimf, params: [-0.2, 0, 0.2]}
        - {name: VSCF, mf: trimf, params: [0, 0.2, 0.4]}
        - {name: SCF, mf: trimf, params: [0.2, 0.4, 0.6]}
        - {name: MCF, mf: trimf, params: [0.4, 0.6, 0.8]}
        - {name: BCF, mf: trimf, params: [0.6, 0.8, 1]}
        - {name: VBCF, mf: trimf, params: [0.8, 1, 1.2]}
        - {name: NVSCF, mf: trimf, params: [-0.4, -0.2, 0]}
        - {name: NSCF, mf: trimf, params: [-0.6, -0.4, -0.2]}
        - {name: NMCF, mf: trimf, params: [-0.8, -0.6, -0.4]}
        - {name: NBCF, mf: trimf, params: [-1, -0.8, -0.6]}
        - {name: NVBCF, mf: trimf, params: [-1.2, -1, -0.8]}
      rules: {e: ZCF, f: ZCF, g: SCF, h: SCF, i: ZCF, j: SCF, k: MCF, l: MCF, m: SCF, n: MCF, o: BCF, p: BCF, r: BCF, s: BCF, t: BCF, u: BCF}
    - place: zero_motor
      range: [-1, 1]
      terms:
        - {name: ZCF, mf: trimf, params: [-0.2, 0, 0.2]}
        - {name: VSCF, mf: trimf, params: [0, 0.2, 0.4]}
        - {name: SCF, mf: trimf, params: [0.2, 0.4, 0.6]}
        - {name: MCF, mf: trimf, params: [0.4, 0.6, 0.8]}
        - {name: BCF, mf: trimf, params: [0.6, 0.8, 1]}
        - {name: VBCF, mf: trimf, params: [0.8, 1, 1.2]}
        - {name: NVSCF, mf: trimf, params: [-0.4, -0.2, 0]}
        - {name: NSCF, mf: trimf, params: [-0.6, -0.4, -0.2]}
        - {name: NMCF, mf: trimf, params: [-0.8, -0.6, -0.4]}
        - {name: NBCF, mf: trimf, params: [-1, -0.8, -0.6]}
        - {name: NVBCF, mf: trimf, params: [-1.2, -1, -0.8]}
      rules: {e: ZCF, f: ZCF, g: NSCF, h: NSCF, i: ZCF, j: NSCF, k: NMCF, l: NMCF, m: NSCF, n: NMCF, o: NBCF, p: NBCF, r: NBCF, s: NBCF, t: NBCF, u: NBCF}
notes: >-
  Table 6.2 gives only some rules ('if the diagnosers are in state 1 or 2 or 3'); the motor column is
  used as an event table IF event THEN motor is <label>, and the zero-motor place takes the complementary
  label (ZF <-> VBF, VSF <-> BF, SF <-> MF), a construction of fdd. Failure labels ZF..VBF are triangles
  peaking at 0, 0.2, ..., 1 (the thesis gives no breakpoints). The transition matrices of section 6.2.4
  are built from Table 6.2: under event e every place moves to each fault place with that column's
  degree and to its zero-fault place with one minus it (Figure 6.2 is lost in the text). The residual
  scales (nominal), detector thresholds, place thresholds and the FDEDS gain are fdd's calibration on
  'fdd simulate specs/induction_motor.yaml' (docs/diagnose.md); the thesis gives none of them. The FDES
  winding base reads the speed residual and the FDES bearing base the current residual through sources
  of their own (speed_residual_w, current_residual_b): the winding base needs the speed 'zero' where the
  bearing base needs it 'big', and the bearing base has no rule for a medium or big current, so one
  scale per residual cannot serve both (docs/diagnose.md, 'End to end').
