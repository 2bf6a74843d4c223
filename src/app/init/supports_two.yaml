supports:
  # Several supports along the tube (at most 4), each with a name, the keys of a
  # one-support `support:` (kc, cc, gap, x, y, shape) and, for a beam or hybrid basis,
  # `at`: its distance from the clamp (m). One is the wear specimen (`wear_specimen:
  # true`; the first by default): the verdict and the pdf are its W̄. The random
  # variables x, y, g are the wear specimen's; another support's by path
  # (supports.guide.gap). A support may have its own `friction:` (default: the study's).
  # ASSUMPTION: a loose guide ring nearer the clamp, 1.5 times the specimen's gap.
  - name: guide
{{GUIDE_AT}}    kc: 2.4e6
    cc: 0.0
    gap: 1.4e-3
  - name: specimen
    wear_specimen: true
{{SPECIMEN_AT}}    # Impact stiffness K_c of the tube on its support (N/m), ovalisation included.
    kc: 2.4e6
    # ASSUMPTION: contact damping C_c (N·s/m); 0 = elastic impacts.
    cc: 0.0
    # Diametral gap g (m): support bore minus tube diameter (the radial clearance is g/2).
    gap: 0.925e-3
    x: 0.0
    y: 0.0
