fdd: 1
kind: fuzzy
name: motor_bearing
description: >-
  Induction-motor bearing fault diagnosers of thesis chapter 6.2 (FDES and FDEDS), rule bases of
  Appendix B tables 3 and 4 in MATLAB rule-list notation. See docs/motor_rules.md.
source: thesis section 6.2 and Appendix B (rule-base used in the FDD program to diagnose the induction motor faults), tables 3 and 4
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
      FDES diagnoser for the induction-motor bearing fault: thesis Appendix B, table 3 ('Rules for
      FDES diagnoser to diagnose the motor bearing fault', 73 rules), FDES rule form (4-8). Places are
      those of Table 6.4 (2 zero bearing failure, 5 bearing failure). 'For motor speed and current
      residuals 1, 2, 3, 4 and 5 denote zero, very small, small, medium and big'. Membership
      functions: the thesis gives no breakpoints. Residuals are 'normalized with respect to the
      nominal motor variables and it takes any value between -1 and 1' (6.2.1) and 'to fuzzify crisp
      events, triangular and trapezoidal membership functions (or others) are used' (5.2.3). The
      labels are magnitudes, so each residual input is the magnitude |r| of the normalised residual on
      [0, 1]; the terms are evenly spaced triangles chosen here (peaks at 0, 0.25, 0.5, 0.75, 1, each
      foot on the neighbouring peak, the end terms' outer feet outside the range as MATLAB places
      them). The places are membership degrees in [0, 1] with the same triangles. Inference: 'the
      Mamdani type expert system is preferred', 'Mamdani's fuzzy implication method (minimum
      operation) associated with max-min composition' and 'the COA method is used' (5.2.3), i.e.
      MATLAB's defaults and/or/implication/aggregation/defuzzification = min/max/min/max/centroid;
      resolution 101 is MATLAB's default (the thesis gives none).
    notes: >-
      Column meaning: the zero-residual rules give '1 5' and the big-speed rules '5 1', so the first
      output column is the fault place (bearing failure) and the second the zero-fault place, the
      reverse of the input order; the outputs are named bearing_next and zero_bearing_next (an output
      may not share an input's name). Pattern: the antecedents enumerate speed residual 1..5, current
      residual 1..3 (very small and small; medium and big currents never appear) and equal place
      labels (zero_bearing k, bearing k) for k = 1..5, except the combinations (3 1 3 3) and (4 1 4
      4), which both tables omit (the numbering confirms 73 rules, and table 4's legible rows have the
      same antecedents at the same numbers). The consequent is (f, 6-f) with f = speed index when the
      current index is 2 or 3 and f = max(speed index - 1, 1) when the current residual is zero. Every
      legible row agrees with this pattern. Reconstructed from the pattern: rule 1 (digits lost), 14
      (the OCR reads consequent '1 3' where every other row of its block reads '1 5'; taken as '1 5'),
      15 and 25 (rows lost), 22 (OCR '2222224', the comma read as a 2), 34 (OCR '245524' for '3155
      24'), 35 (OCR '3 \ge 11'). Rule 12 was read with its '[' as '1' ('121132215'). Because only
      equal place labels appear, no rule fires when the places differ in label, e.g. for the healthy
      places zero_bearing 1, bearing 0: the output is then the midpoint of its range.
    inputs:
      - name: speed_residual
        range: [0, 1]
        description: magnitude of the normalised speed residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: current_residual
        range: [0, 1]
        description: magnitude of the normalised stator current residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: zero_bearing
        range: [0, 1]
        description: membership of place 2, zero bearing failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: bearing
        range: [0, 1]
        description: membership of place 5, bearing failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
    outputs:
      - name: bearing_next
        range: [0, 1]
        description: next membership of place 5, bearing failure (first consequent column)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: zero_bearing_next
        range: [0, 1]
        description: next membership of place 2, zero bearing failure (second consequent column)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
    rules:
      - "1[1 1 1 1, 1 5 (1) : 1"
      - "2[1 1 2 2, 1 5 (1) : 1"
      - "3[1 1 3 3, 1 5 (1) : 1"
      - "4[1 1 4 4, 1 5 (1) : 1"
      - "5[1 1 5 5, 1 5 (1) : 1"
      - "6[1 2 1 1, 1 5 (1) : 1"
      - "7[1 2 2 2, 1 5 (1) : 1"
      - "8[1 2 3 3, 1 5 (1) : 1"
      - "9[1 2 4 4, 1 5 (1) : 1"
      - "10[1 2 5 5, 1 5 (1) : 1"
      - "11[1 3 1 1, 1 5 (1) : 1"
      - "12[1 3 2 2, 1 5 (1) : 1"
      - "13[1 3 3 3, 1 5 (1) : 1"
      - "14[1 3 4 4, 1 5 (1) : 1"
      - "15[1 3 5 5, 1 5 (1) : 1"
      - "16[2 1 1 1, 1 5 (1) : 1"
      - "17[2 1 2 2, 1 5 (1) : 1"
      - "18[2 1 3 3, 1 5 (1) : 1"
      - "19[2 1 4 4, 1 5 (1) : 1"
      - "20[2 1 5 5, 1 5 (1) : 1"
      - "21[2 2 1 1, 2 4 (1) : 1"
      - "22[2 2 2 2, 2 4 (1) : 1"
      - "23[2 2 3 3, 2 4 (1) : 1"
      - "24[2 2 4 4, 2 4 (1) : 1"
      - "25[2 2 5 5, 2 4 (1) : 1"
      - "26[2 3 1 1, 2 4 (1) : 1"
      - "27[2 3 2 2, 2 4 (1) : 1"
      - "28[2 3 3 3, 2 4 (1) : 1"
      - "29[2 3 4 4, 2 4 (1) : 1"
      - "30[2 3 5 5, 2 4 (1) : 1"
      - "31[3 1 1 1, 2 4 (1) : 1"
      - "32[3 1 2 2, 2 4 (1) : 1"
      - "33[3 1 4 4, 2 4 (1) : 1"
      - "34[3 1 5 5, 2 4 (1) : 1"
      - "35[3 2 1 1, 3 3 (1) : 1"
      - "36[3 2 2 2, 3 3 (1) : 1"
      - "37[3 2 3 3, 3 3 (1) : 1"
      - "38[3 2 4 4, 3 3 (1) : 1"
      - "39[3 2 5 5, 3 3 (1) : 1"
      - "40[3 3 1 1, 3 3 (1) : 1"
      - "41[3 3 2 2, 3 3 (1) : 1"
      - "42[3 3 3 3, 3 3 (1) : 1"
      - "43[3 3 4 4, 3 3 (1) : 1"
      - "44[3 3 5 5, 3 3 (1) : 1"
      - "45[4 1 1 1, 3 3 (1) : 1"
      - "46[4 1 2 2, 3 3 (1) : 1"
      - "47[4 1 3 3, 3 3 (1) : 1"
      - "48[4 1 5 5, 3 3 (1) : 1"
      - "49[4 2 1 1, 4 2 (1) : 1"
      - "50[4 2 2 2, 4 2 (1) : 1"
      - "51[4 2 3 3, 4 2 (1) : 1"
      - "52[4 2 4 4, 4 2 (1) : 1"
      - "53[4 2 5 5, 4 2 (1) : 1"
      - "54[4 3 1 1, 4 2 (1) : 1"
      - "55[4 3 2 2, 4 2 (1) : 1"
      - "56[4 3 3 3, 4 2 (1) : 1"
      - "57[4 3 4 4, 4 2 (1) : 1"
      - "58[4 3 5 5, 4 2 (1) : 1"
      - "59[5 1 1 1, 4 2 (1) : 1"
      - "60[5 1 2 2, 4 2 (1) : 1"
      - "61[5 1 3 3, 4 2 (1) : 1"
      - "62[5 1 4 4, 4 2 (1) : 1"
      - "63[5 1 5 5, 4 2 (1) : 1"
      - "64[5 2 1 1, 5 1 (1) : 1"
      - "65[5 2 2 2, 5 1 (1) : 1"
      - "66[5 2 3 3, 5 1 (1) : 1"
      - "67[5 2 4 4, 5 1 (1) : 1"
      - "68[5 2 5 5, 5 1 (1) : 1"
      - "69[5 3 1 1, 5 1 (1) : 1"
      - "70[5 3 2 2, 5 1 (1) : 1"
      - "71[5 3 3 3, 5 1 (1) : 1"
      - "72[5 3 4 4, 5 1 (1) : 1"
      - "73[5 3 5 5, 5 1 (1) : 1"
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
      FDEDS diagnoser for the induction-motor bearing fault: thesis Appendix B, table 4 ('Rules for
      FDEDS diagnoser to diagnose the motor bearing fault'), FDEDS rule form (4-9): 'for FDEDS
      diagnoser, in these columns 1, 2, 3, 4 and 5 stands for membership degrees of negative big
      changes, negative medium change, zero, positive medium change, positive big change'. The change
      outputs lie on [-1, 1] with evenly spaced triangles (peaks at -1, -0.5, 0, 0.5, 1), chosen here.
      Only 47 of the 73 rules are carried; see missing_rules and notes. Membership functions: the
      thesis gives no breakpoints. Residuals are 'normalized with respect to the nominal motor
      variables and it takes any value between -1 and 1' (6.2.1) and 'to fuzzify crisp events,
      triangular and trapezoidal membership functions (or others) are used' (5.2.3). The labels are
      magnitudes, so each residual input is the magnitude |r| of the normalised residual on [0, 1];
      the terms are evenly spaced triangles chosen here (peaks at 0, 0.25, 0.5, 0.75, 1, each foot on
      the neighbouring peak, the end terms' outer feet outside the range as MATLAB places them). The
      places are membership degrees in [0, 1] with the same triangles. Inference: 'the Mamdani type
      expert system is preferred', 'Mamdani's fuzzy implication method (minimum operation) associated
      with max-min composition' and 'the COA method is used' (5.2.3), i.e. MATLAB's defaults
      and/or/implication/aggregation/defuzzification = min/max/min/max/centroid; resolution 101 is
      MATLAB's default (the thesis gives none).
    notes: >-
      Only the printed, readable rules are carried; no rule was invented. missing_rules lists the 26
      rules not carried. Elided by the thesis itself ('...'): rules 36-40, 43, 44, 46, 48, 49, 59-61,
      63-65, 67-70. Printed but unreadable in the OCR: rules 22, 24, 50, 51, 52, 54. Of these, 22 and
      24 lost their row (only '(1) : 1' survives); 50 reads '4222244', whose consequent is '4 4' only
      if the comma was read as a 2 as in table 3 rule 22, which is not certain enough to carry; 51
      reads '1 2 2 2 , + +', 52 '4200, 00' and 54 '+200, 00' or '1200 11'. The antecedents of all 26
      would be those of table 3's rules with the same numbers; their consequents are unknown. Read
      with a guessed antecedent digit (the consequent is legible, the antecedent follows from the
      rule's number because the antecedents are those of table 3, as every legible row shows): 19 (OCR
      '21/1/55' read as 2 1 4 4, 5 5) and 53 (OCR '1 2 5 5 2 2' read as 4 2 5 5, 2 2). Rules 55 and 56
      are the OCR rows '50[4322, 44]' and '50[4333, 43]' whose row number is misread but whose
      antecedents are exactly those of rules 55 and 56. Rules 14 and 15 were read with '[' as '1' and
      '.' for ','. Output order as in the FDES table (first the change of the bearing place, then of
      the zero-bearing place).
    inputs:
      - name: speed_residual
        range: [0, 1]
        description: magnitude of the normalised speed residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: current_residual
        range: [0, 1]
        description: magnitude of the normalised stator current residual (6.2.1)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: zero_bearing
        range: [0, 1]
        description: membership of place 2, zero bearing failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
      - name: bearing
        range: [0, 1]
        description: membership of place 5, bearing failure (Table 6.4)
        terms:
          - {name: zero, mf: trimf, params: [-0.25, 0, 0.25]}
          - {name: very_small, mf: trimf, params: [0, 0.25, 0.5]}
          - {name: small, mf: trimf, params: [0.25, 0.5, 0.75]}
          - {name: medium, mf: trimf, params: [0.5, 0.75, 1]}
          - {name: big, mf: trimf, params: [0.75, 1, 1.25]}
    outputs:
      - name: bearing_change
        range: [-1, 1]
        description: change of place 5, bearing failure (first consequent column)
        terms:
          - {name: negative_big, mf: trimf, params: [-1.5, -1, -0.5]}
          - {name: negative_medium, mf: trimf, params: [-1, -0.5, 0]}
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: positive_medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: positive_big, mf: trimf, params: [0.5, 1, 1.5]}
      - name: zero_bearing_change
        range: [-1, 1]
        description: change of place 2, zero bearing failure (second consequent column)
        terms:
          - {name: negative_big, mf: trimf, params: [-1.5, -1, -0.5]}
          - {name: negative_medium, mf: trimf, params: [-1, -0.5, 0]}
          - {name: zero, mf: trimf, params: [-0.5, 0, 0.5]}
          - {name: positive_medium, mf: trimf, params: [0, 0.5, 1]}
          - {name: positive_big, mf: trimf, params: [0.5, 1, 1.5]}
    missing_rules: [22, 24, 36, 37, 38, 39, 40, 43, 44, 46, 48, 49, 50, 51, 52, 54, 59, 60, 61, 63, 64, 65, 67, 68, 69, 70]
    rules:
      - "1[1 1 1 1, 3 3 (1) : 1"
      - "2[1 1 2 2, 1 1 (1) : 1"
      - "3[1 1 3 3, 1 1 (1) : 1"
      - "4[1 1 4 4, 1 1 (1) : 1"
      - "5[1 1 5 5, 1 1 (1) : 1"
      - "6[1 2 1 1, 3 4 (1) : 1"
      - "7[1 2 2 2, 3 3 (1) : 1"
      - "8[1 2 3 3, 4 2 (1) : 1"
      - "9[1 2 4 4, 1 2 (1) : 1"
      - "10[1 2 5 5, 1 4 (1) : 1"
      - "11[1 3 1 1, 3 3 (1) : 1"
      - "12[1 3 2 2, 4 4 (1) : 1"
      - "13[1 3 3 3, 4 5 (1) : 1"
      - "14[1 3 4 4, 4 5 (1) : 1"
      - "15[1 3 5 5, 4 3 (1) : 1"
      - "16[2 1 1 1, 3 3 (1) : 1"
      - "17[2 1 2 2, 4 4 (1) : 1"
      - "18[2 1 3 3, 5 5 (1) : 1"
      - "19[2 1 4 4, 5 5 (1) : 1"
      - "20[2 1 5 5, 4 5 (1) : 1"
      - "21[2 2 1 1, 4 4 (1) : 1"
      - "23[2 2 3 3, 4 4 (1) : 1"
      - "25[2 2 5 5, 4 5 (1) : 1"
      - "26[2 3 1 1, 4 5 (1) : 1"
      - "27[2 3 2 2, 3 3 (1) : 1"
      - "28[2 3 3 3, 4 4 (1) : 1"
      - "29[2 3 4 4, 4 5 (1) : 1"
      - "30[2 3 5 5, 5 5 (1) : 1"
      - "31[3 1 1 1, 4 1 (1) : 1"
      - "32[3 1 2 2, 3 5 (1) : 1"
      - "33[3 1 4 4, 4 3 (1) : 1"
      - "34[3 1 5 5, 3 3 (1) : 1"
      - "35[3 2 1 1, 3 3 (1) : 1"
      - "41[3 3 2 2, 4 4 (1) : 1"
      - "42[3 3 3 3, 3 3 (1) : 1"
      - "45[4 1 1 1, 5 3 (1) : 1"
      - "47[4 1 3 3, 4 4 (1) : 1"
      - "53[4 2 5 5, 2 2 (1) : 1"
      - "55[4 3 2 2, 4 4 (1) : 1"
      - "56[4 3 3 3, 4 3 (1) : 1"
      - "57[4 3 4 4, 4 3 (1) : 1"
      - "58[4 3 5 5, 4 2 (1) : 1"
      - "62[5 1 4 4, 4 4 (1) : 1"
      - "66[5 2 3 3, 3 5 (1) : 1"
      - "71[5 3 3 3, 4 4 (1) : 1"
      - "72[5 3 4 4, 3 3 (1) : 1"
      - "73[5 3 5 5, 3 3 (1) : 1"
# How 'fdd diagnose --rules specs/motor_bearing.yaml' runs this rule base on the output of
# 'fdd residuals specs/induction_motor.yaml' (the syntax of a diagnoser's sources and places):
# the residual columns each input reads and the calibration of specs/motor_diagnoser.yaml
# (docs/diagnose.md, 'End to end'; the thesis gives no scales). A column named after an input
# is read as is instead; '--bind INPUT=COLUMN[:SCALE]' overrides a binding.
sources:
  - name: speed_residual
    column: r.speed
    nominal: 0.0095
    magnitude: true
    description: "|r.speed| scaled so that 0.95 % is 'big' (motor_diagnoser.yaml's speed_residual)"
  - name: current_residual
    columns: [r.ia, r.ib, r.ic]
    combine: rms
    nominal: 0.6
    magnitude: true
    systems: [fdes]
    description: >-
      RMS of the three phase-current residuals scaled so that 60 % is 'big': table 3 has no rule for
      a medium or big current (motor_diagnoser.yaml's current_residual_b)
  - name: current_residual
    columns: [r.ia, r.ib, r.ic]
    combine: rms
    nominal: 0.17
    magnitude: true
    systems: [fdeds]
    description: RMS of the three phase-current residuals, scaled so that 17 % of nominal is 'big'
places:
  - name: bearing
    threshold: 0.55
    description: >-
      alarm threshold of motor_diagnoser.yaml; with no detector the place starts at once, and the
      healthy run settles at 0.50, the winding fault (Scenario II) at 0.34, the bearing fault at 0.61
