# A starting study for wearwork ({{BASIS}} modal basis), written by `wearwork init`.
#
# Every number below is an EXAMPLE (the room-temperature rig of Delaune, de Langre &
# Phalippou 2000): replace each with your rig's before you trust a verdict. Lines marked
# ASSUMPTION are choices the laboratory must make and state; record each one under
# `assumptions:` at the end, so that the report shows it.
#
# Units: SI (m, kg, s, N, Pa) except keys ending in _hz (hertz) and _deg (degrees);
# damping ratios xi are fractions (0.0037 = 0.37 %). Every key is described in
# docs/STUDY.md. Next: `wearwork check FILE` (validation and a preview of the nominal
# sample), then `wearwork run FILE --samples 40` for a first look, then the full run.

# Short name: the output folder is reports/<name>/ (letters, digits, _ and -).
name: my_study
# Free text (Markdown), shown at the top of the report: what the test is for.
description: |
  Before a long impact-sliding wear test: does the chosen excitation give one stable
  vibratory regime, or several?

