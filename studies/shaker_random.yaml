# ILLUSTRATIVE: a shaker-driven cantilever tube against two flat anti-vibration bars, driven
# by a random force (a shaker fed band-limited noise, as rigs that mimic flow turbulence
# are), on the beam reading of studies/rig_beam.yaml. Units: SI except f_hz and band_hz
# (Hz), PSDs (N²/Hz) and angle_deg (°). None of these numbers is a measured rig.
name: shaker_random
description: |
  ILLUSTRATIVE. Does a fretting-wear test of a cantilever tube between two flat bars,
  driven by a shaker with a random force, give one stable vibratory regime? The tube is
  the beam of studies/rig_beam.yaml and the bars those of studies/avb_flat_bars.yaml; the
  drive is a stationary Gaussian force, flat from 4 to 40 Hz (the tube's first mode and
  its neighbourhood), independent in x and y, at the tube's tip.

rig:
  # The beam of studies/rig_beam.yaml (docs/MODEL.md §6): segment 1 the cantilever tube
  # (l = 551 mm, 13.8/9.5 mm, E = 2.14e11 Pa, rho = 8440 kg/m3) on the root spring
  # K1 = 1e4 N·m/rad, a rigid body of 1.51 kg at its tip on the link spring K2 = 1e3
  # N·m/rad. ASSUMPTION: the body stands for the shaker's stinger coupling and armature
  # (on a real shaker rig: its own measured mass), contact at 404 mm. In air.
  normalisation: contact
  basis:
    beam:
      n_modes: 6
      xi: [0.0037, 0.0142, 0.015]   # Table 1 of the paper (modes 4-6 the third's)
      model:
        root_k_rot: 1.0e4
        segments:
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24}
        bodies:
          - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}
        contact_at: 0.404
        drive_at: {body: 0}

support:
  shape: flat_bars
  # ILLUSTRATIVE: as studies/avb_flat_bars.yaml, the bars' normal along x, lying along y
  angle_deg: 0.0
  kc: 2.4e6
  cc: 0.0
  gap: 0.925e-3    # nominal; cases draw it
  x: 0.0
  y: 0.0

friction:
  model: stick_slip
  mu: 0.225        # nominal (mid-range of the paper's Table 2); cases draw it
  # ASSUMPTION (stick parameters): as studies/avb_flat_bars.yaml
  k_t: 5.0e5
  v_stick: 1.0e-4

drive:
  random:
    # ILLUSTRATIVE: 2.5 N rms per direction, flat over 4-40 Hz (about the eccentric
    # generator's 2.5 N amplitude of studies/avb_flat_bars.yaml, spread over a band that
    # holds the first mode, 7.9 Hz, and not the second, 97 Hz); cases draw the rms
    x: {band_hz: [4.0, 40.0], rms_n: 2.5}
    y: {band_hz: [4.0, 40.0], rms_n: 2.5}
    lines: 128     # cosines per direction (docs/MODEL.md §2.2a)
  at: 0.551        # the shaker's stinger at the tube's tip (m from the clamp)

time:
  dt: 3.0e-5       # the step of studies/rig_beam.yaml
  # ILLUSTRATIVE: 12 s simulated, the mean over the last 8 s (about 60 periods of the
  # first mode), so that a run takes seconds; with a random force W̄ also varies with the
  # realisation over a window this short, and a study for a real test would simulate
  # longer or show W̄ converged.
  t_end: 12.0
  t_avg: 4.0

sampling:
  samples: 64
  seed: 32

assumptions:
  - what: the rig
    value: the beam reading of studies/rig_beam.yaml (tube 551 mm, 13.8/9.5 mm, a 1.51 kg body at its tip, contact at 404 mm)
    why: ILLUSTRATIVE - a known, checked beam model stands in for a laboratory's shaker rig; replace it with yours (the tip body with your stinger and armature mass).
  - what: the drive
    value: a random force flat over 4-40 Hz, 2.5 N rms in x and in y (the x rms drawn from 2-3 N), independent, at the tube's tip
    why: ILLUSTRATIVE - of the size of the eccentric generator's force in studies/avb_flat_bars.yaml, over a band that holds the first mode; a real test gives its shaker's measured force spectrum (`psd:` table).
  - what: the force's realisation
    value: one per parameter set (its seed, case and index), 128 lines per direction; the first 16 sets run once more with another realisation (the default `drive.random.repeat_sets`)
    why: the realisation is part of each sample, so the pdf of W̄ mixes the parameters' spread with the force's; the report estimates the realisation's share of W̄'s variance from the 16 repeated sets (`drive.random.realisations` would run several per set instead).
  - what: simulated time
    value: 12 s, the mean over the last 8 s
    why: ILLUSTRATIVE - short enough that a run takes seconds; a random drive's W̄ over 8 s varies between realisations, a real study simulates longer or shows W̄ converged.
  - what: the support and friction
    value: as studies/avb_flat_bars.yaml (two flat bars, normal along x, gap 0.925 mm, K_c 2.4e6 N/m, stick/slip mu 0.225)
    why: ILLUSTRATIVE - so that this study and studies/avb_flat_bars.yaml differ only in the drive.

cases:
  - name: shaker
    description: The random shaker drive, its uncertain settings drawn.
    random:
      frms: {uniform: {min: 2.0, max: 3.0}}
      mu:   {uniform: {min: 0.15, max: 0.30}}
      x:    {uniform: {min: -0.045e-3, max: 0.045e-3}}
      g:    {uniform: {min: 0.85e-3, max: 1.0e-3}}
    names:
      frms: drive.random.x.rms_n
