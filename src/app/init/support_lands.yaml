  # The support's shape: a broached hole of equal flat lands (3 a trefoil, 4 a
  # quatrefoil); near a corner the tube touches two lands at once. The gap below is the
  # inscribed diameter minus the tube's diameter.
  shape: lands
  lands: 3
  # ASSUMPTION: the direction of land 0's normal in the (x, y) frame (degrees); land k
  # is at angle_deg + 360 k / lands.
  angle_deg: 90.0
