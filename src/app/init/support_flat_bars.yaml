  # The support's shape: two parallel flat bars (anti-vibration bars). They touch the
  # tube along their normal only (along their length it slides freely); the gap below is
  # the distance between the bars minus the tube's diameter (g/2 each side).
  shape: flat_bars
  # ASSUMPTION: the direction of the bars' normal in the (x, y) frame (degrees).
  angle_deg: 0.0
