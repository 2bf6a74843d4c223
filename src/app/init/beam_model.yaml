        # The tube as Euler-Bernoulli beam finite elements, clamped at x = 0 (m).
        # ASSUMPTION: the root's rotational stiffness K1 (N·m/rad); remove the key for a
        # fully clamped root.
        root_k_rot: 1.0e4
        # Uniform segments from the root outwards: length (m), outer and inner diameter
        # (m), Young's modulus e (Pa), density rho (kg/m^3), optional
        # added_mass_per_length (kg/m: the fluid's added mass), elements (default 8).
        segments:
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24}
        # Lumped bodies: the exciter. at (m from the root), mass (kg), inertia (kg·m^2)
        # about its centre, offset (m) of its centre along the tube, k_rot (N·m/rad) of
        # the link that joins it to the tube (remove for a rigid attachment).
        bodies:
          - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}
        # ASSUMPTION: where the support touches the tube (m from the root).
        contact_at: 0.404
        # Where the exciter's force acts: {body: 0} (the centre of bodies[0]) or
        # {position: 0.551} (m from the root).
        drive_at: {body: 0}
