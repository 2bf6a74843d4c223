//! Issue 31's checks that need no paper: flat bars, lands and several supports against
//! closed forms or independent computations, with the tolerances of the issue (never
//! widened); and every lane kernel bit for bit against the scalar reference on them.

use std::f64::consts::PI;
use wearwork::dynamics::params::{
    ContactParams, DriveParams, EccentricParams, FrictionParams, OtherSupport, Params, Shape,
    TimeParams,
};
use wearwork::dynamics::{self, FrictionModel, NoHistory, Options, Regimes, VecHistory};
use wearwork::rig::{ModalBasis, Mode};
use wearwork::study::{self, DELAUNE2000};

fn mode(f_hz: f64, m_kg: f64, xi: f64) -> Mode {
    let w = 2.0 * PI * f_hz;
    Mode {
        f_hz,
        m_kg,
        k_n_per_m: m_kg * w * w,
        xi,
        phi_contact: 1.0,
        phi_drive: 1.0,
    }
}

fn friction(mu: f64) -> FrictionParams {
    FrictionParams {
        model: FrictionModel::StickSlip,
        mu_d: mu,
        mu_s: mu,
        k_t: 5e5,
        c_t: 100.0,
        v_stick: 1e-4,
        v_reg: 1e-3,
    }
}

fn contact(gap: f64, shape: Shape) -> ContactParams {
    ContactParams {
        kc: 1e6,
        cc: 0.0,
        gap,
        x0: 0.0,
        y0: 0.0,
        shape,
    }
}

/// One mode, no drive, no friction, the given support.
fn one_mode(m: Mode, c: ContactParams, dt: f64, t_end: f64) -> Params {
    Params {
        basis: ModalBasis { modes: vec![m] },
        contact: c,
        friction: friction(0.0),
        drive: DriveParams::Eccentric(EccentricParams {
            m1: 0.0,
            m2: 0.0,
            r: 0.0,
            alpha: 0.0,
            beta_rad: 0.0,
            f_hz: 15.9,
        }),
        time: TimeParams {
            dt,
            t_end,
            t_avg: 0.0,
        },
        regimes: Regimes::default(),
        others: Vec::new(),
    }
}

fn paper_case(name: &str) -> Params {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    s.case(name, &[]).unwrap().nominal_params()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A one-mode model without friction hits one flat bar (k ≪ K_c, ζ = 0.01): the contact
/// lasts π/ω_d and the tube leaves with the restitution exp(−ζπ/√(1−ζ²)) of the linear
/// impact oscillator, ω_n = √((k + K_c)/m), ζ = C_c/(2 m ω_n): both within 1 %, on each
/// bar (θ = 30° and the opposite one).
#[test]
fn flat_bar_impact_is_the_linear_impact_oscillator() {
    let m = mode(1.0, 1.0, 0.0);
    let kc = 1e6;
    let wn = ((m.k_n_per_m + kc) / m.m_kg).sqrt();
    let zeta = 0.01;
    let cc = 2.0 * m.m_kg * wn * zeta;
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let duration = PI / wd;
    let restitution = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
    let theta = 30f64.to_radians();
    let mut c = contact(2e-3, Shape::FlatBars { angle_rad: theta });
    c.cc = cc;
    let p = one_mode(m, c, 1e-7, 0.025);
    for sign in [1.0, -1.0] {
        let v0 = 0.1;
        let (nx, ny) = (sign * theta.cos(), sign * theta.sin());
        let opts = Options {
            initial: Some((vec![0.0, 0.0], vec![v0 * nx, v0 * ny])),
            ..Default::default()
        };
        let mut h = VecHistory::new(&p, 0.0, p.time.t_end, 100_000_000);
        dynamics::simulate(&p, &opts, &mut h).unwrap();
        let rows = &h.rows;
        let first = rows.iter().position(|r| r.f_n > 0.0).expect("it touches");
        let last = rows.iter().rposition(|r| r.f_n > 0.0).unwrap();
        assert!(
            rows[first..=last].iter().all(|r| r.f_n > 0.0),
            "one contact"
        );
        let got = (last - first + 1) as f64 * p.time.dt;
        assert!(
            rel(got, duration) < 0.01,
            "contact {got:.6e} s vs π/ω_d = {duration:.6e} s"
        );
        // normal speeds just before and just after the contact, from positions along n
        let along = |i: usize| rows[i].ux * nx + rows[i].uy * ny;
        let dt = p.time.dt;
        let v_in = (along(first - 1) - along(first - 11)) / (10.0 * dt);
        let v_out = (along(last + 11) - along(last + 1)) / (10.0 * dt);
        let e = -v_out / v_in;
        eprintln!(
            "flat bar (normal {sign:+}): contact {got:.6e} s vs π/ω_d {duration:.6e} s ({:.2e}); restitution {e:.6} vs {restitution:.6} ({:.2e})",
            rel(got, duration),
            rel(e, restitution)
        );
        assert!(
            rel(e, restitution) < 0.01,
            "restitution {e:.5} vs {restitution:.5} (v_in {v_in:.5} m/s)"
        );
        // and the other bar is never reached: the tube rebounds along the same normal
        let across = |i: usize| -rows[i].ux * ny + rows[i].uy * nx;
        assert!(across(last + 11).abs() < 1e-9, "no motion along the bars");
    }
}

/// Flat bars driven along their length with a clearance never reached across: W̄ = 0 and
/// no contact, where a ring of the same gap is touched.
#[test]
fn flat_bars_driven_along_their_length_are_never_touched() {
    let mut p = paper_case("case1");
    p.time.t_end = 2.0;
    p.time.t_avg = 1.0;
    p.drive.eccentric_mut().unwrap().m1 = 0.012;
    p.drive.eccentric_mut().unwrap().m2 = 0.012; // a force along u only: F_v = 0
    p.drive.eccentric_mut().unwrap().beta_rad = 0.0; // u = x
    p.contact.x0 = 0.0;
    p.contact.y0 = 0.0;
    let ring = dynamics::simulate(&p, &Options::default(), &mut NoHistory).unwrap();
    assert!(
        ring.outputs.contact_fraction > 0.01,
        "the ring is touched: {:?}",
        ring.outputs
    );
    p.contact.shape = Shape::FlatBars {
        angle_rad: PI / 2.0,
    };
    let bars = dynamics::simulate(&p, &Options::default(), &mut NoHistory).unwrap();
    assert_eq!(bars.outputs.wbar_w, 0.0);
    assert_eq!(bars.outputs.contact_fraction, 0.0);
    assert_eq!(bars.outputs.impacts_per_second, 0.0);
}

/// A tube whirling in permanent contact: one mode (10 Hz, 1 kg, ξ = 0.01) driven by a
/// rotating force at 20 Hz whose free orbit (10 mm) is twice the clearance (5 mm), stick/slip
/// friction μ = 0.2, K_c = 2.4e7 N/m, C_c = 2000 N·s/m (penetration about 2 µm, under the 24 µm at which a
/// 64-land hole's neighbouring lands would be touched at once).
fn whirling() -> Params {
    let m = Mode {
        phi_drive: 1.0,
        ..mode(10.0, 1.0, 0.01)
    };
    let w = 2.0 * PI * 20.0;
    let f0 = 10e-3 * (m.m_kg * w * w - m.k_n_per_m);
    let mut p = one_mode(m, contact(10e-3, Shape::Ring), 1e-5, 3.0);
    p.contact.kc = 2.4e7;
    // a contact damper (ζ about 0.2 on the contact stiffness) so that bounces die out and
    // the tube stays pressed against the hole (in the steady whirl δ̇ = 0: it takes nothing)
    p.contact.cc = 2000.0;
    p.friction = friction(0.2);
    // one eccentric mass: F = α (2π f)² r m1, rotating
    p.drive = DriveParams::Eccentric(EccentricParams {
        m1: f0 / (w * w * 0.05),
        m2: 0.0,
        r: 0.05,
        alpha: 1.0,
        beta_rad: 0.0,
        f_hz: 20.0,
    });
    p.time.t_avg = 1.5;
    p
}

/// A broached hole of 64 lands is nearly a ring: on a whirling sample, W̄ within 1 %.
#[test]
fn sixty_four_lands_are_a_ring() {
    let mut p = whirling();
    // started on the whirl: x = −ρ cos ωt, y = −ρ sin ωt at ρ = c (the free response above
    // resonance is in opposition to the force)
    let (c, w) = (0.5 * p.contact.gap, 2.0 * PI * p.drive.f_hz());
    let opts = Options {
        initial: Some((vec![-c, 0.0], vec![0.0, -c * w])),
        ..Default::default()
    };
    let ring = dynamics::simulate(&p, &opts, &mut NoHistory).unwrap();
    let o = &ring.outputs;
    assert!(
        o.orbit_turns_per_cycle.abs() > 0.9 && o.contact_fraction > 0.99 && o.wbar_w > 0.0,
        "a whirling sample: {o:?}"
    );
    p.contact.shape = Shape::Lands {
        n: 64,
        angle_rad: 0.1,
    };
    let lands = dynamics::simulate(&p, &opts, &mut NoHistory).unwrap();
    let err = rel(lands.outputs.wbar_w, ring.outputs.wbar_w);
    eprintln!(
        "64 lands vs ring: W̄ {:.6e} vs {:.6e} W, relative difference {err:.3e}",
        lands.outputs.wbar_w, ring.outputs.wbar_w
    );
    assert!(err < 0.01, "W̄ differs by {err:.3e}");
    // (and 8 lands are not a ring: the check can tell)
    p.contact.shape = Shape::Lands {
        n: 8,
        angle_rad: 0.1,
    };
    let eight = dynamics::simulate(&p, &opts, &mut NoHistory).unwrap();
    eprintln!("8 lands: W̄ {:.6e} W", eight.outputs.wbar_w);
    assert!(rel(eight.outputs.wbar_w, ring.outputs.wbar_w) > 0.01);
}

/// A trefoil is the same hole turned by 120°: the drive turned by 120° gives the same W̄
/// (to rounding: the orbit is the same one, turned).
#[test]
fn trefoil_turned_by_120_degrees_with_the_drive_gives_the_same_wear() {
    let mut p = paper_case("case1");
    p.time.t_end = 2.0;
    p.time.t_avg = 1.0;
    p.contact.x0 = 0.0;
    p.contact.y0 = 0.0;
    p.contact.shape = Shape::Lands {
        n: 3,
        angle_rad: 0.3,
    };
    let a = dynamics::simulate(&p, &Options::default(), &mut NoHistory).unwrap();
    assert!(a.outputs.wbar_w > 0.0, "{:?}", a.outputs);
    let mut q = p.clone();
    q.drive.eccentric_mut().unwrap().beta_rad += 2.0 * PI / 3.0;
    q.contact.shape = Shape::Lands {
        n: 3,
        angle_rad: 0.3 + 2.0 * PI / 3.0,
    };
    let b = dynamics::simulate(&q, &Options::default(), &mut NoHistory).unwrap();
    let err = rel(b.outputs.wbar_w, a.outputs.wbar_w);
    eprintln!(
        "trefoil turned by 120°: W̄ {:.9e} vs {:.9e} W, relative difference {err:.3e}",
        b.outputs.wbar_w, a.outputs.wbar_w
    );
    assert!(err < 1e-6, "W̄ differs by {err:.3e}");
    // and a drive turned by 60° meets the hole differently
    let mut r = p.clone();
    r.drive.eccentric_mut().unwrap().beta_rad += PI / 3.0;
    let c = dynamics::simulate(&r, &Options::default(), &mut NoHistory).unwrap();
    assert!(
        rel(c.outputs.wbar_w, a.outputs.wbar_w) > 1e-3,
        "{} vs {}",
        c.outputs.wbar_w,
        a.outputs.wbar_w
    );
}

/// Two JSON trees equal, numbers within `tol` relative (others exactly); `at` their path.
fn close(a: &serde_json::Value, b: &serde_json::Value, tol: f64, at: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= tol * x.abs().max(y.abs()),
                "{at}: {x:e} vs {y:e}"
            );
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (k, v) in x {
                close(v, &y[k], tol, &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                close(u, v, tol, &format!("{at}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// A trefoil's and a quatrefoil's lands, each sample's two nearest in two slots (the
/// kernel's form for N ≤ 4), give what every land in a slot of its own gives
/// (`Options::faces_each`, the form of any other N): the same motion to the bit, every
/// output within 1e-12 (the sums over two lands touched at once taken in another order),
/// on samples that touch two lands at once and whose nearer touched land changes (the two
/// states swap slots); and the lane kernels the same bits as the scalar form.
#[test]
fn the_two_nearest_lands_are_every_land_on_its_own() {
    for n in [3, 4] {
        let mut p = paper_case("case1");
        p.time.t_end = 1.5;
        p.time.t_avg = 0.75;
        p.contact.shape = Shape::Lands { n, angle_rad: 0.3 };
        // (a quatrefoil's corners are further out, at √2 c: a stronger drive reaches them)
        p.drive.eccentric_mut().unwrap().alpha *= if n == 4 { 2.0 } else { 1.0 };
        let each = Options {
            faces_each: true,
            ..Default::default()
        };
        let run = |o: &Options| {
            let mut h = VecHistory::new(&p, 0.0, p.time.t_end, 1_000_000);
            let r = dynamics::simulate(&p, o, &mut h).unwrap();
            (r, h.rows)
        };
        let ((two, h2), (all, ha)) = (run(&Options::default()), run(&each));
        assert_eq!(h2.len(), ha.len());
        let c = 0.5 * p.contact.gap;
        let normals = p.contact.shape.normals();
        let (mut corners, mut swaps, mut last) = (0, 0, None);
        for (a, b) in h2.iter().zip(&ha) {
            assert_eq!(
                (a.t, a.ux, a.uy),
                (b.t, b.ux, b.uy),
                "the motion at t = {}",
                a.t
            );
            assert!((a.f_n - b.f_n).abs() <= 1e-12 * b.f_n.abs(), "t = {}", a.t);
            let (rx, ry) = (a.ux - p.contact.x0, a.uy - p.contact.y0);
            let touched = normals
                .iter()
                .filter(|(nx, ny)| rx * nx + ry * ny > c)
                .count();
            assert!(touched <= 2, "{touched} lands at t = {}", a.t);
            corners += usize::from(touched == 2);
            // two lands touched at this row and the one before, the nearer one changed:
            // their states swap slots
            let p: Vec<f64> = normals.iter().map(|(nx, ny)| rx * nx + ry * ny).collect();
            let top = (0..n).max_by(|&i, &j| p[i].total_cmp(&p[j])).unwrap();
            let now = (touched == 2).then_some(top);
            if let (Some(x), Some(y)) = (last, now) {
                swaps += usize::from(x != y);
            }
            last = now;
        }
        eprintln!(
            "{n} lands: W̄ {:.12e} vs {:.12e} W, two lands touched at {corners} of {} steps, the nearer of two touched changing at {swaps}",
            two.outputs.wbar_w,
            all.outputs.wbar_w,
            h2.len()
        );
        assert!(corners > 100, "two lands at once at {corners} steps only");
        assert!(swaps > 0, "two touched lands never swap slots");
        assert!(two.outputs.wbar_w > 0.0);
        let json = |r: &dynamics::Run| serde_json::to_value(r).unwrap();
        close(&json(&two), &json(&all), 1e-12, "run");
        // and every lane kernel the bits of the scalar form, on samples of both
        let mut ps = Vec::new();
        for i in 0..9 {
            let mut q = p.clone();
            q.time.t_end = 0.6;
            q.time.t_avg = 0.3;
            q.drive.eccentric_mut().unwrap().beta_rad = 0.7 * i as f64;
            ps.push(q);
        }
        let single: Vec<_> = ps
            .iter()
            .map(|q| dynamics::simulate(q, &Options::default(), &mut NoHistory))
            .collect();
        for kernel in dynamics::LaneKernel::ALL
            .into_iter()
            .filter(|k| k.available())
        {
            let refs: Vec<&Params> = ps.iter().collect();
            let batch = dynamics::simulate_batch_on(kernel, &refs);
            assert_eq!(batch, single, "{n} lands on {}", kernel.name());
        }
    }
}

/// A support of the paper's case 1 (phi 0.4 of the wear specimen's, gap 1 m: never
/// touched) named `guide`.
fn untouched_guide(p: &Params) -> OtherSupport {
    OtherSupport {
        name: "guide".into(),
        phi: p.basis.modes.iter().map(|m| 0.4 * m.phi_contact).collect(),
        contact: ContactParams {
            gap: 1.0,
            ..p.contact.clone()
        },
        friction: p.friction.clone(),
    }
}

/// A second support that is never touched leaves every output of the first unchanged
/// (within 1e-12), and reports no contact itself.
#[test]
fn an_untouched_second_support_changes_nothing() {
    for shape in [Shape::Ring, Shape::FlatBars { angle_rad: 0.7 }] {
        let mut p = paper_case("case1");
        p.time.t_end = 2.0;
        p.time.t_avg = 1.0;
        p.contact.shape = shape;
        let one = dynamics::simulate(&p, &Options::default(), &mut NoHistory).unwrap();
        let mut two = p.clone();
        two.others.push(untouched_guide(&p));
        let both = dynamics::simulate(&two, &Options::default(), &mut NoHistory).unwrap();
        let (a, b) = (&one.outputs, &both.outputs);
        let pairs = [
            (a.wbar_w, b.wbar_w),
            (a.contact_fraction, b.contact_fraction),
            (a.impacts_per_second, b.impacts_per_second),
            (a.fn_mean_n, b.fn_mean_n),
            (a.fn_max_n, b.fn_max_n),
            (a.stick_fraction, b.stick_fraction),
            (a.sliding_speed_m_s, b.sliding_speed_m_s),
            (a.impact_speed_m_s, b.impact_speed_m_s),
            (a.orbit_turns_per_cycle, b.orbit_turns_per_cycle),
        ];
        let worst = pairs
            .iter()
            .map(|(x, y)| (x - y).abs() / x.abs().max(1e-300))
            .fold(0.0, f64::max);
        eprintln!(
            "{}: an untouched second support moves the outputs by {worst:.1e} at most",
            shape.key()
        );
        for (i, (x, y)) in pairs.into_iter().enumerate() {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1e-300),
                "{}: output {i}: {x:e} vs {y:e}",
                shape.key()
            );
        }
        assert_eq!(a.regime, b.regime);
        assert!(a.wbar_w > 0.0);
        // the history gives the tube's displacement at the guide: Σ 0.4 φ q = 0.4 u
        let mut h = VecHistory::new(&two, 1.9, two.time.t_end, 1_000_000);
        dynamics::simulate(&two, &Options::default(), &mut h).unwrap();
        assert!(h.rows.len() > 100);
        for r in &h.rows {
            let (gx, gy) = r.others[0];
            assert!(
                (gx - 0.4 * r.ux).abs() <= 1e-12 * r.ux.abs() + 1e-18,
                "{r:?}"
            );
            assert!(
                (gy - 0.4 * r.uy).abs() <= 1e-12 * r.uy.abs() + 1e-18,
                "{r:?}"
            );
            assert_eq!(r.others[1], (0.0, 0.0));
        }
        assert_eq!(b.others.len(), 1);
        let g = &b.others[0];
        assert_eq!(g.name, "guide");
        assert_eq!(g.outputs.wbar_w, 0.0);
        assert_eq!(g.outputs.contact_fraction, 0.0);
    }
}

/// Two supports, both touched: the energy balance closes (drive work = modal damping +
/// contact damping + friction + ΔE, within 1 %) with each support's share, and the shares
/// go where they belong — the wear specimen without a contact damper dissipates nothing in
/// one, the guide without friction nothing by friction (exactly), and each the other.
#[test]
fn energy_balance_per_support() {
    let mut p = paper_case("case1");
    p.time.t_end = 2.0;
    p.time.t_avg = 1.0;
    p.contact.cc = 0.0;
    p.drive.eccentric_mut().unwrap().m1 = 0.024;
    p.drive.eccentric_mut().unwrap().m2 = 0.0;
    let mut guide = untouched_guide(&p);
    guide.phi = p.basis.modes.iter().map(|m| 0.9 * m.phi_contact).collect();
    guide.contact.gap = 0.8 * p.contact.gap;
    guide.contact.cc = 20.0;
    guide.contact.shape = Shape::Lands {
        n: 4,
        angle_rad: 0.2,
    };
    guide.friction.mu_d = 0.0;
    guide.friction.mu_s = 0.0;
    p.others.push(guide);
    let run = dynamics::simulate(
        &p,
        &Options {
            energy: true,
            ..Default::default()
        },
        &mut NoHistory,
    )
    .unwrap();
    let e = run.energy.unwrap();
    eprintln!(
        "two supports: residual {:.3e}, {e:?}, {:?}",
        e.relative_residual(),
        run.support_energy
    );
    assert!(
        e.relative_residual().abs() < 0.01,
        "residual {:.3e}: {e:?}",
        e.relative_residual()
    );
    assert!(run.outputs.wbar_w > 0.0 && run.outputs.others[0].outputs.contact_fraction > 0.0);
    let [spec, guide] = run.support_energy[..] else {
        panic!("two supports: {:?}", run.support_energy)
    };
    assert_eq!(spec.contact_damping, 0.0);
    assert_eq!(guide.friction, 0.0);
    assert!(spec.friction > 0.01 * e.drive_work, "{spec:?}");
    assert!(guide.contact_damping > 0.001 * e.drive_work, "{guide:?}");
    assert!(rel(spec.friction + guide.friction, e.friction) < 1e-12);
    assert!(
        rel(
            spec.contact_damping + guide.contact_damping,
            e.contact_damping
        ) < 1e-12
    );
}

/// The stability limit with two supports is sharp: a pressed system (gap 0: a linear
/// spring at each support) at 0.95 × the limit damps a perturbation, at 1.05 × grows it.
#[test]
fn stability_limit_with_two_supports_is_sharp() {
    let modes = vec![mode(30.0, 0.5, 0.02), mode(300.0, 0.1, 0.3)];
    let mut p = one_mode(modes[0], contact(0.0, Shape::Ring), 1e-5, 0.05);
    p.basis.modes = modes;
    p.basis.modes[1].phi_contact = -0.7;
    p.friction.model = FrictionModel::Regularized;
    p.others.push(OtherSupport {
        name: "guide".into(),
        phi: vec![0.5, 1.0],
        contact: ContactParams {
            kc: 3e6,
            ..contact(0.0, Shape::Ring)
        },
        friction: p.friction.clone(),
    });
    let one_alone = {
        let mut q = p.clone();
        q.others.clear();
        q.stability_limit()
    };
    let limit = p.stability_limit();
    assert!(limit < 0.9 * one_alone, "{limit:e} vs {one_alone:e}");
    let growth = |factor: f64| {
        let mut q = p.clone();
        q.time.dt = factor * limit;
        q.time.t_end = 3000.0 * q.time.dt;
        let opts = Options {
            initial: Some((vec![1e-9, 0.0, 0.0, 0.0], vec![0.0; 4])),
            ..Default::default()
        };
        let mut h = VecHistory::new(&q, 0.9 * q.time.t_end, q.time.t_end, 1_000_000);
        match dynamics::simulate(&q, &opts, &mut h) {
            Err(_) => f64::INFINITY,
            Ok(_) => h.rows.iter().map(|r| r.ux.abs()).fold(0.0, f64::max) / 1e-9,
        }
    };
    let (lo, hi) = (growth(0.95), growth(1.05));
    assert!(lo < 1.0, "below the limit: ×{lo:.3e}");
    assert!(hi > 1e3, "above the limit: ×{hi:.3e}");
}

/// Every lane kernel gives, bit for bit, what the scalar reference gives each sample
/// alone, on flat bars, lands, two and four supports, mixed in one batch (groups split
/// where the structure changes), a diverging sample among them.
#[test]
fn lanes_are_bit_identical_on_any_rig() {
    let base = {
        let mut p = paper_case("case1");
        p.time.t_end = 0.6;
        p.time.t_avg = 0.3;
        p
    };
    let mut ps = Vec::new();
    for i in 0..22 {
        let mut p = base.clone();
        p.friction.mu_d = 0.15 + 0.01 * i as f64;
        p.friction.mu_s = p.friction.mu_d;
        p.drive.eccentric_mut().unwrap().beta_rad = 0.2 * i as f64;
        match i / 5 {
            0 => p.contact.shape = Shape::FlatBars { angle_rad: 0.4 },
            1 => {
                p.contact.shape = Shape::Lands {
                    n: 3,
                    angle_rad: 0.1 * i as f64,
                }
            }
            2 => {
                let mut g = untouched_guide(&p);
                g.contact.gap = 0.5 * p.contact.gap;
                g.contact.shape = Shape::FlatBars { angle_rad: 1.0 };
                p.others.push(g);
            }
            _ => {
                for k in 0..3 {
                    let mut g = untouched_guide(&p);
                    g.name = format!("s{k}");
                    g.contact.gap = (0.6 + 0.2 * k as f64) * p.contact.gap;
                    g.phi = p
                        .basis
                        .modes
                        .iter()
                        .map(|m| (0.3 + 0.2 * k as f64) * m.phi_contact)
                        .collect();
                    p.others.push(g);
                }
            }
        }
        ps.push(p);
    }
    ps[7].contact.kc = 1e12; // diverges
    let single: Vec<_> = ps
        .iter()
        .map(|p| dynamics::simulate(p, &Options::default(), &mut NoHistory))
        .collect();
    assert!(single[7].is_err(), "{:?}", single[7]);
    assert!(single.iter().enumerate().all(|(i, r)| i == 7 || r.is_ok()));
    for kernel in dynamics::LaneKernel::ALL {
        if !kernel.available() {
            eprintln!("SKIPPED: {} is not available here", kernel.name());
            continue;
        }
        let refs: Vec<&Params> = ps.iter().collect();
        let batch = dynamics::simulate_batch_on(kernel, &refs);
        for (i, (b, s)) in batch.iter().zip(&single).enumerate() {
            assert_eq!(b, s, "sample {i} on {}", kernel.name());
        }
    }
}
