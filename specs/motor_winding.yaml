fdd: 1
kind: fuzzy
name: motor_winding
description: >-
  Induction-motor stator winding fault diagnosers of thesis chapter 6.2 (FDES and FDEDS), rule
  bases of Appendix B tables 1 and 2 in MATLAB rule-list notation. See docs/motor_rules.md.
source: thesis section 6.2 and Appendix B (rule-base used in the FDD program to diagnose the induction motor faults), tables 1 and 2
systems:
  fdes:
    type: mamdani
    and: min
    or: max
    implication: min
    aggregation: max
    defuzzification: centroid
    resolution: 101
    notation: native
    description: >-
      FDES diagnoser for the induction-motor stator winding fault: thesis Appendix B, table 1 ('Rules
      for FDES diagnoser to diagnose the motor stator winding fault', 54 rules), built as in
      6.2.3-6.2.4 with the FDES rule form (4-8): IF events AND places THEN next places. Places are
      those of Table 6.4 (3 zero winding failure, 6 winding failure). Membership functions: the thesis
      gives no breakpoints. Residuals are 'normalized with respect to the nominal motor variables and
      it takes any value between -1 and 1' (6.2.1) and 'to fuzzify crisp events, triangular and
      trapezoidal membership functions (or others) are used' (5.2.3). The labels are magnitudes, so
      each residual input is the magnitude |r| of the normalised residual on [0, 1]; the terms are
      evenly spaced triangles chosen here (peaks at 0, 0.5, 1, each foot on the neighbouring peak, the
      end terms' outer feet outside the range as MATLAB places them). The places are membership
      degrees in [0, 1] with the same triangles. Inference: 'the Mamdani type expert system is
      preferred', 'Mamdani's fuzzy implication method (minimum operation) associated with max-min
      composition' and 'the COA method is used' (5.2.3), i.e. MATLAB's defaults
      and/or/implication/aggregation/defuzzification = min/max/min/max/centroid; resolution 101 is
      MATLAB's default (the thesis gives none).
    notes: >-
      Column meaning: the printed consequent of the zero-residual rules is '1 3' and that of the big-
      current rules is '3 1', so the first output column is the fault place (winding failure) and the
      second the zero-fault place, the reverse of the input order (speed, current, zero_winding,
      winding); with zero residuals the winding failure degree is 'zero'. The outputs are named
      winding_next and zero_winding_next because the schema forbids an output named like an input.
      Pattern: the antecedents enumerate speed residual 1..2 (the big speed label 3 never appears),
      current residual 1..3, zero_winding 1..3 and winding 1..3 in lexicographic order; the consequent
      depends on the residuals only: speed zero and current c give (c, 4-c), speed medium gives (1, 3)
      whatever the current. Every legible row agrees with this pattern. Reconstructed from the pattern
      because the OCR lost or garbled digits: rules 4, 16, 17, 24, 25, 31, 32, 38 and 39; rule 10's
      digits are read from an unnumbered OCR line in its position. The other rows were read directly,
      some through OCR noise that changes no digit: '.' for ',', a missing '[' or ',', '12' for '[2'
      (rule 37), misread row numbers ('18' for 8, an Arabic-Indic digit for 9) and a Cyrillic 'З' for
      3 (rules 6, 12, 18, 27, 33); rows split over two OCR lines were merged and ghost lines dropped
      (seven surplus OCR lines in all, e.g. '20 [1 [1 2 2 2, 2 1' between rules 23 and 24). Rules
      45-54 are legible. With a big speed residual no rule fires (the output is the midpoint of its
      range).
    inputs:
      - name: speed_residual
        range: [0, 1]
        description: magnitude of the normalised speed residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: current_residual
        range: [0, 1]
        description: magnitude of the normalised stator current residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: zero_winding
        range: [0, 1]
        description: membership of place 3, zero winding failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: winding
        range: [0, 1]
        description: membership of place 6, winding failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
    outputs:
      - name: winding_next
        range: [0, 1]
        description: next membership of place 6, winding failure (first consequent column)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: zero_winding_next
        range: [0, 1]
        description: next membership of place 3, zero winding failure (second consequent column)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
    rules:
      - "1[1 1 1 1, 1 3 (1) : 1"
      - "2[1 1 1 2, 1 3 (1) : 1"
      - "3[1 1 1 3, 1 3 (1) : 1"
      - "4[1 1 2 1, 1 3 (1) : 1"
      - "5[1 1 2 2, 1 3 (1) : 1"
      - "6[1 1 2 3, 1 3 (1) : 1"
      - "7[1 1 3 1, 1 3 (1) : 1"
      - "8[1 1 3 2, 1 3 (1) : 1"
      - "9[1 1 3 3, 1 3 (1) : 1"
      - "10[1 2 1 1, 2 2 (1) : 1"
      - "11[1 2 1 2, 2 2 (1) : 1"
      - "12[1 2 1 3, 2 2 (1) : 1"
      - "13[1 2 2 1, 2 2 (1) : 1"
      - "14[1 2 2 2, 2 2 (1) : 1"
      - "15[1 2 2 3, 2 2 (1) : 1"
      - "16[1 2 3 1, 2 2 (1) : 1"
      - "17[1 2 3 2, 2 2 (1) : 1"
      - "18[1 2 3 3, 2 2 (1) : 1"
      - "19[1 3 1 1, 3 1 (1) : 1"
      - "20[1 3 1 2, 3 1 (1) : 1"
      - "21[1 3 1 3, 3 1 (1) : 1"
      - "22[1 3 2 1, 3 1 (1) : 1"
      - "23[1 3 2 2, 3 1 (1) : 1"
      - "24[1 3 2 3, 3 1 (1) : 1"
      - "25[1 3 3 1, 3 1 (1) : 1"
      - "26[1 3 3 2, 3 1 (1) : 1"
      - "27[1 3 3 3, 3 1 (1) : 1"
      - "28[2 1 1 1, 1 3 (1) : 1"
      - "29[2 1 1 2, 1 3 (1) : 1"
      - "30[2 1 1 3, 1 3 (1) : 1"
      - "31[2 1 2 1, 1 3 (1) : 1"
      - "32[2 1 2 2, 1 3 (1) : 1"
      - "33[2 1 2 3, 1 3 (1) : 1"
      - "34[2 1 3 1, 1 3 (1) : 1"
      - "35[2 1 3 2, 1 3 (1) : 1"
      - "36[2 1 3 3, 1 3 (1) : 1"
      - "37[2 2 1 1, 1 3 (1) : 1"
      - "38[2 2 1 2, 1 3 (1) : 1"
      - "39[2 2 1 3, 1 3 (1) : 1"
      - "40[2 2 2 1, 1 3 (1) : 1"
      - "41[2 2 2 2, 1 3 (1) : 1"
      - "42[2 2 2 3, 1 3 (1) : 1"
      - "43[2 2 3 1, 1 3 (1) : 1"
      - "44[2 2 3 2, 1 3 (1) : 1"
      - "45[2 2 3 3, 1 3 (1) : 1"
      - "46[2 3 1 1, 1 3 (1) : 1"
      - "47[2 3 1 2, 1 3 (1) : 1"
      - "48[2 3 1 3, 1 3 (1) : 1"
      - "49[2 3 2 1, 1 3 (1) : 1"
      - "50[2 3 2 2, 1 3 (1) : 1"
      - "51[2 3 2 3, 1 3 (1) : 1"
      - "52[2 3 3 1, 1 3 (1) : 1"
      - "53[2 3 3 2, 1 3 (1) : 1"
      - "54[2 3 3 3, 1 3 (1) : 1"
  fdeds:
    type: mamdani
    and: min
    or: max
    implication: min
    aggregation: max
    defuzzification: centroid
    resolution: 101
    notation: native
    description: >-
      FDEDS diagnoser for the induction-motor stator winding fault: thesis Appendix B, table 2
      (printed as 'Rules for FDES FDEDS diagnoser to diagnose the motor stator winding fault', 54
      rules), with the FDEDS rule form (4-9): IF events AND places THEN change in places; 'for FDEDS
      diagnoser, in these columns 1, 2 and 3 stands for membership degrees of negative big changes,
      zero, positive big change'. The change outputs lie on [-1, 1] with evenly spaced triangles
      (peaks at -1, 0, 1), chosen here. Membership functions: the thesis gives no breakpoints.
      Residuals are 'normalized with respect to the nominal motor variables and it takes any value
      between -1 and 1' (6.2.1) and 'to fuzzify crisp events, triangular and trapezoidal membership
      functions (or others) are used' (5.2.3). The labels are magnitudes, so each residual input is
      the magnitude |r| of the normalised residual on [0, 1]; the terms are evenly spaced triangles
      chosen here (peaks at 0, 0.5, 1, each foot on the neighbouring peak, the end terms' outer feet
      outside the range as MATLAB places them). The places are membership degrees in [0, 1] with the
      same triangles. Inference: 'the Mamdani type expert system is preferred', 'Mamdani's fuzzy
      implication method (minimum operation) associated with max-min composition' and 'the COA method
      is used' (5.2.3), i.e. MATLAB's defaults and/or/implication/aggregation/defuzzification =
      min/max/min/max/centroid; resolution 101 is MATLAB's default (the thesis gives none).
    notes: >-
      Transcribed rule for rule from the OCR; no digit had to be guessed. Rules 1-33 are printed run
      together (e.g. '2[1112,21(1):1') and were split by the fixed arity of 4 antecedent and 2
      consequent indices; rules 35, 50 and 51 lack the '[' in the OCR. Unlike the FDES table the
      consequents follow no regular pattern and are carried as printed. Output order as in the FDES
      table (first the change of the winding place, then of the zero-winding place), assumed from the
      appendix text which names 'zero stator winding fault and winding fault' in the same words for
      both tables. Antecedents are the same 54 combinations as table 1 (no rule for a big speed
      residual).
    inputs:
      - name: speed_residual
        range: [0, 1]
        description: magnitude of the normalised speed residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: current_residual
        range: [0, 1]
        description: magnitude of the normalised stator current residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: zero_winding
        range: [0, 1]
        description: membership of place 3, zero winding failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: winding
        range: [0, 1]
        description: membership of place 6, winding failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: big, mf: trimf, params: [0.5, 1, 1.5]}
    outputs:
      - name: winding_change
        range: [-1, 1]
        description: change of place 6, winding failure (first consequent column)
        terms:
          - {name: negative_big, mf: trimf, params: [-2, -1, 0]}
          - {name: zero, mf: trimf, params: [-1, 0, 1]}
          - {name: positive_big, mf: trimf, params: [0, 1, 2]}
      - name: zero_winding_change
        range: [-1, 1]
        description: change of place 3, zero winding failure (second consequent column)
        terms:
          - {name: negative_big, mf: trimf, params: [-2, -1, 0]}
          - {name: zero, mf: trimf, params: [-1, 0, 1]}
          - {name: positive_big, mf: trimf, params: [0, 1, 2]}
    rules:
      - "1[1 1 1 1, 2 2 (1) : 1"
      - "2[1 1 1 2, 2 1 (1) : 1"
      - "3[1 1 1 3, 2 1 (1) : 1"
      - "4[1 1 2 1, 2 2 (1) : 1"
      - "5[1 1 2 2, 1 1 (1) : 1"
      - "6[1 1 2 3, 1 2 (1) : 1"
      - "7[1 1 3 1, 2 2 (1) : 1"
      - "8[1 1 3 2, 2 2 (1) : 1"
      - "9[1 1 3 3, 2 3 (1) : 1"
      - "10[1 2 1 1, 2 2 (1) : 1"
      - "11[1 2 1 2, 2 1 (1) : 1"
      - "12[1 2 1 3, 2 1 (1) : 1"
      - "13[1 2 2 1, 3 3 (1) : 1"
      - "14[1 2 2 2, 3 2 (1) : 1"
      - "15[1 2 2 3, 3 2 (1) : 1"
      - "16[1 2 3 1, 2 3 (1) : 1"
      - "17[1 2 3 2, 2 2 (1) : 1"
      - "18[1 2 3 3, 2 2 (1) : 1"
      - "19[1 3 1 1, 2 2 (1) : 1"
      - "20[1 3 1 2, 2 2 (1) : 1"
      - "21[1 3 1 3, 2 2 (1) : 1"
      - "22[1 3 2 1, 2 1 (1) : 1"
      - "23[1 3 2 2, 2 1 (1) : 1"
      - "24[1 3 2 3, 2 1 (1) : 1"
      - "25[1 3 3 1, 2 1 (1) : 1"
      - "26[1 3 3 2, 2 1 (1) : 1"
      - "27[1 3 3 3, 2 1 (1) : 1"
      - "28[2 1 1 1, 3 2 (1) : 1"
      - "29[2 1 1 2, 3 2 (1) : 1"
      - "30[2 1 1 3, 3 2 (1) : 1"
      - "31[2 1 2 1, 3 1 (1) : 1"
      - "32[2 1 2 2, 3 2 (1) : 1"
      - "33[2 1 2 3, 3 2 (1) : 1"
      - "34[2 1 3 1, 3 1 (1) : 1"
      - "35[2 1 3 2, 3 2 (1) : 1"
      - "36[2 1 3 3, 3 3 (1) : 1"
      - "37[2 2 1 1, 1 1 (1) : 1"
      - "38[2 2 1 2, 1 1 (1) : 1"
      - "39[2 2 1 3, 2 1 (1) : 1"
      - "40[2 2 2 1, 1 1 (1) : 1"
      - "41[2 2 2 2, 2 2 (1) : 1"
      - "42[2 2 2 3, 1 3 (1) : 1"
      - "43[2 2 3 1, 1 1 (1) : 1"
      - "44[2 2 3 2, 1 2 (1) : 1"
      - "45[2 2 3 3, 2 1 (1) : 1"
      - "46[2 3 1 1, 2 1 (1) : 1"
      - "47[2 3 1 2, 3 2 (1) : 1"
      - "48[2 3 1 3, 3 3 (1) : 1"
      - "49[2 3 2 1, 3 1 (1) : 1"
      - "50[2 3 2 2, 3 2 (1) : 1"
      - "51[2 3 2 3, 3 3 (1) : 1"
      - "52[2 3 3 1, 3 3 (1) : 1"
      - "53[2 3 3 2, 3 2 (1) : 1"
      - "54[2 3 3 3, 3 3 (1) : 1"
# How 'fdd diagnose --rules specs/motor_winding.yaml' runs this rule base on the output of
# 'fdd residuals specs/induction_motor.yaml' (the syntax of a diagnoser's sources and places):
# the residual columns each input reads and the calibration of specs/motor_diagnoser.yaml
# (docs/diagnose.md, 'End to end'; the thesis gives no scales). A column named after an input
# is read as is instead; '--bind INPUT=COLUMN[:SCALE]' overrides a binding.
sources:
  - name: speed_residual
    column: r.speed
    nominal: 0.2
    magnitude: true
    systems: [fdes]
    description: >-
      |r.speed| scaled so that 20 % is 'big': table 1 isolates the winding only while the speed
      residual is 'zero' (motor_diagnoser.yaml's speed_residual_w)
  - name: speed_residual
    column: r.speed
    nominal: 0.0095
    magnitude: true
    systems: [fdeds]
    description: "|r.speed| scaled so that 0.95 % is 'big' (motor_diagnoser.yaml's speed_residual)"
  - name: current_residual
    columns: [r.ia, r.ib, r.ic]
    combine: rms
    nominal: 0.17
    magnitude: true
    description: RMS of the three phase-current residuals, scaled so that 17 % of nominal is 'big'
places:
  - name: winding
    threshold: 0.55
    description: >-
      alarm threshold of motor_diagnoser.yaml; with no detector the place starts at once, and the
      healthy run settles at 0.18, the bearing fault (Scenario I) at 0.47, the winding fault at 0.58
