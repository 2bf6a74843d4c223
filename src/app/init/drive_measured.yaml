drive:
  # The exciter: a force history measured on the rig (a force gauge at the shaker's
  # stinger, say), replayed at the drive point (docs/MODEL.md §2.7b). The file is a CSV
  # beside this study: a header line `t_s,fx_n,fy_n`, then one row per sample time
  # (s, N, N), times increasing; lines starting with # are comments. The record is
  # interpolated linearly between rows; its SHA-256 is in the run's provenance.
  measured:
    # ASSUMPTION: `wearwork init` wrote an EXAMPLE record beside this study (one period
    # of an elliptic force at {{F_HZ}} Hz, 4 N along x, 2 N along y): replace it with
    # the force measured on your rig.
    file: {{RECORD}}
    # Replayed periodically (true; period_s: the period, default the record's span plus
    # its last interval) or once (false: the record must then last the whole run).
    repeat: true
    # A factor on the force (drawn below).
    scale: 1.0
{{DRIVE_AT}}
