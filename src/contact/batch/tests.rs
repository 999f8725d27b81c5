//! The law at lane width 4 (the packed kernel) against width 1 (the
//! scalar composition), bit for bit.
use super::super::{Bending, Damping, PairCoeffs, evaluate_audited, evaluate_with};
use super::*;
use crate::contact::lanes::Packed as PackedSet;
use crate::contact::{Coeffs, PairTable};
use crate::isa::{Avx2, Baseline, Simd};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Runs `$body` with `$S` each instruction set this CPU runs.
macro_rules! every_isa {
    ($S:ident => $body:block) => {{
        {
            type $S = Baseline;
            $body
        }
        if Avx2::new().is_some() {
            type $S = Avx2;
            $body
        }
    }};
}

/// The token of `S`, whose tests run only where the CPU has it.
fn token<S: PackedSet>() -> S {
    S::new().expect("a set this CPU runs")
}

fn vec3(rng: &mut ChaCha8Rng, s: f64) -> DVec3 {
    DVec3::new(
        rng.random_range(-s..s),
        rng.random_range(-s..s),
        rng.random_range(-s..s),
    )
}

/// A random touching pair, its history (fresh, small or at a limit) and coefficients.
fn contact(rng: &mut ChaCha8Rng) -> (Geometry, History) {
    let n = vec3(rng, 1.0).normalize();
    let (ra, rb) = (rng.random_range(3e-3..8e-3), rng.random_range(3e-3..8e-3));
    let m = |r: f64| 4500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let (ma, mb) = (m(ra), m(rb));
    let (ia, ib) = (0.4 * ma * ra * ra, 0.4 * mb * rb * rb);
    let pc = PairConst::new((ra, ma, ia), (rb, mb, ib));
    // spin and speed scales spread so that some contacts slide, roll or
    // twist past their limits and others stick
    let vs = 10f64.powf(rng.random_range(-4.0..0.5));
    let g = Geometry::particles_with(
        n,
        rng.random_range(1e-8..1e-4),
        (ra, ma, ia, vec3(rng, vs), vec3(rng, vs * 100.0)),
        (rb, mb, ib, vec3(rng, vs), vec3(rng, vs * 100.0)),
        &pc,
    );
    let mut h = History::default();
    match rng.random_range(0..4) {
        0 => {}
        1 => {
            h.started = true;
        }
        _ => {
            h.started = true;
            let hs = 10f64.powf(rng.random_range(-9.0..-4.0));
            h.s = vec3(rng, hs);
            h.b = vec3(rng, hs);
            h.vb_prev = vec3(rng, vs);
            h.ab_prev = vec3(rng, vs * 1e3);
            h.twist = rng.random_range(-1e-3..1e-3);
            h.wt_prev = rng.random_range(-vs * 100.0..vs * 100.0);
            h.at_prev = rng.random_range(-1e3..1e3);
            if rng.random_range(0..8) == 0 {
                h.s = DVec3::ZERO;
            }
            if rng.random_range(0..8) == 0 {
                h.b = n * 1e-6; // rotates to zero length
            }
        }
    }
    (g, h)
}

/// A random wall contact (a static or a rotating wall, its lever arm
/// off the normal) and its history.
fn wall_contact(rng: &mut ChaCha8Rng) -> (Geometry, History) {
    let (pair, h) = contact(rng);
    let r = pair.radius_i;
    let m = 4500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    let vs = pair.v_i.length().max(1e-6);
    let omega = match rng.random_range(0..3) {
        0 => DVec3::ZERO,
        _ => vec3(rng, vs * 50.0),
    };
    let g = Geometry::wall(
        (pair.n, pair.overlap),
        (r, m, 0.4 * m * r * r, pair.v_i, pair.w_i),
        (vec3(rng, 0.5), DVec3::ZERO, omega),
    );
    (g, h)
}

fn coeffs(rng: &mut ChaCha8Rng) -> PairCoeffs {
    let mut c = PairCoeffs::hooke(
        10f64.powf(rng.random_range(3.0..6.0)),
        10f64.powf(rng.random_range(2.5..5.5)),
        rng.random_range(0.1..0.95),
    );
    c.mu_s = rng.random_range(0.0..0.8);
    c.mu_r = rng.random_range(0.0..0.3);
    c.mu_t = rng.random_range(0.0..0.3);
    c.eta_r = rng.random_range(0.0..1.5);
    if rng.random_range(0..3) == 0 {
        c.kr = Some(10f64.powf(rng.random_range(2.0..5.0)));
    }
    if rng.random_range(0..3) == 0 {
        c.kt = Some(10f64.powf(rng.random_range(-3.0..0.0)));
    }
    c
}

fn bits(o: &ContactOut, h: &History) -> Vec<u64> {
    let mut v: Vec<u64> = [
        o.force_i, o.torque_i, o.torque_j, h.s, h.b, h.vb_prev, h.ab_prev,
    ]
    .iter()
    .flat_map(|d| d.to_array())
    .map(f64::to_bits)
    .collect();
    v.extend(
        [o.fn_elastic, h.twist, h.wt_prev, h.at_prev]
            .iter()
            .map(|x| x.to_bits()),
    );
    v.push(h.k_tan_prev.to_bits());
    v.push(h.started as u64);
    v
}

/// [`evaluate`] for pairs or for walls.
type Packed = fn(
    ContactLaw,
    &PairTable,
    &[Geometry; LANES],
    &mut [History; LANES],
    f64,
) -> [ContactOut; LANES];

/// The packed kernel `batch` against the scalar law (`PAIR` as the
/// contacts `make` builds) over 3,000 batches of random contacts in
/// every law: the same bits in every lane, and each limit (sliding,
/// twisting, rolling) engaged in a fair share of them.
fn same_bits_in_every_branch<const PAIR: bool>(
    seed: u64,
    make: fn(&mut ChaCha8Rng) -> (Geometry, History),
    batch: Packed,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut engaged = [0usize; 3];
    for round in 0..3000 {
        let law = ContactLaw {
            normal: NormalModel::Hooke,
            damping: [Damping::Rd, Damping::Nrd][round % 2],
            rolling: [Rolling::Epsd, Rolling::None][(round / 2) % 5 / 4],
            bending: [Bending::Rsr, Bending::Ssr, Bending::Objective][(round / 3) % 3],
            twisting: round % 7 != 0,
        };
        assert!(supports(law));
        let t = PairTable::new(&coeffs(&mut rng));
        let dt = [1e-6, 1e-5][round % 2];
        let cs: Vec<(Geometry, History)> = (0..LANES).map(|_| make(&mut rng)).collect();
        let g: [Geometry; LANES] = std::array::from_fn(|k| cs[k].0);
        let mut hb: [History; LANES] = std::array::from_fn(|k| cs[k].1);
        let out = batch(law, &t, &g, &mut hb, dt);
        for k in 0..LANES {
            let mut hs = cs[k].1;
            let o = evaluate_with::<PAIR>(law, &t, &g[k], &mut hs, dt);
            assert_eq!(
                bits(&out[k], &hb[k]),
                bits(&o, &hs),
                "round {round} lane {k} {law:?}\nbatch {:?} {:?}\nscalar {o:?} {hs:?}",
                out[k],
                hb[k]
            );
            // count the limits the scalar kernel hit, to know the test reaches them
            let fn_el = o.fn_elastic;
            let f_t = o.force_i - o.force_i.dot(g[k].n) * g[k].n;
            if f_t.length() >= t.c.mu_s * fn_el * (1.0 - 1e-12) && t.c.mu_s > 0.0 {
                engaged[0] += 1;
            }
            if law.twisting
                && (hs.twist * crate::contact::twisting::stiffness(t.c.kt, t.c.ks, g[k].r_roll))
                    .abs()
                    >= t.c.mu_t * g[k].r_roll * fn_el * (1.0 - 1e-12)
            {
                engaged[1] += 1;
            }
            if law.rolling == Rolling::Epsd && hs.b.length() > 0.0 {
                let kr = crate::contact::rolling::stiffness(t.c.kr, t.c.ks);
                let arm = if law.bending == Bending::Objective {
                    g[k].r_roll
                } else {
                    g[k].radius_i
                };
                let f_el = kr * hs.b.length();
                if f_el * arm >= t.c.mu_r * g[k].r_roll * fn_el * 0.999 {
                    engaged[2] += 1;
                }
            }
        }
    }
    // every limit taken in a fair share of the contacts
    assert!(
        engaged.iter().all(|&e| e > 300),
        "limits engaged: {engaged:?}"
    );
}

#[test]
fn same_bits_as_the_scalar_kernel_in_every_branch() {
    every_isa!(S => {
        same_bits_in_every_branch::<true>(7, contact, |law, t, g, h, dt| {
            let (k, mut e) = (Coeffs::splat(&t.k), [Audited::default(); LANES]);
            evaluate::<S, true, false>(token(), law, &k, g, &mut h.each_mut(), dt, &mut e)
        });
    });
}

#[test]
fn walls_same_bits_as_the_scalar_kernel_in_every_branch() {
    every_isa!(S => {
        same_bits_in_every_branch::<false>(11, wall_contact, |law, t, g, h, dt| {
            let (k, mut e) = (Coeffs::splat(&t.k), [Audited::default(); LANES]);
            evaluate::<S, false, false>(token(), law, &k, g, &mut h.each_mut(), dt, &mut e)
        });
    });
}

/// Hertz-Mindlin coefficients with friction, from random moduli.
fn hertz_coeffs(rng: &mut ChaCha8Rng) -> PairCoeffs {
    let e_star = 10f64.powf(rng.random_range(6.0..9.0));
    let mut c = PairCoeffs::hertz(
        e_star,
        e_star * rng.random_range(0.3..0.45),
        rng.random_range(0.1..0.95),
    );
    let h = coeffs(rng);
    (c.mu_s, c.mu_r, c.mu_t, c.eta_r, c.kr, c.kt) = (h.mu_s, h.mu_r, h.mu_t, h.eta_r, h.kr, h.kt);
    c.mu_v = rng.random_range(0.0..3.0);
    c.cdt_threshold = 10f64.powf(rng.random_range(-4.0..1.0));
    c
}

/// The laws the first test leaves out (Hertz-Mindlin, CDT and viscous
/// rolling) over 3,000 batches: the law at lane width 4 ([`evaluate_all`])
/// and at width 1 give the same bits on every contact; the Coulomb limit,
/// the Mindlin rescaling and both sides of the CDT threshold are taken.
fn other_laws_same_bits<const PAIR: bool>(
    seed: u64,
    make: fn(&mut ChaCha8Rng) -> (Geometry, History),
    batch: Packed,
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut engaged = [0usize; 4];
    for round in 0..3000 {
        let hertz = round % 3 != 0;
        let law = ContactLaw {
            normal: [NormalModel::Hooke, NormalModel::Hertz][hertz as usize],
            damping: [Damping::Rd, Damping::Nrd][round % 2],
            rolling: [Rolling::Cdt, Rolling::Viscous, Rolling::Epsd, Rolling::None]
                [(round / 2) % 4],
            bending: [Bending::Rsr, Bending::Ssr, Bending::Objective][(round / 8) % 3],
            twisting: round % 5 != 0,
        };
        let mut c = if hertz {
            hertz_coeffs(&mut rng)
        } else {
            coeffs(&mut rng)
        };
        c.mu_v = rng.random_range(0.0..3.0);
        c.cdt_threshold = 10f64.powf(rng.random_range(-4.0..1.0));
        let t = PairTable::new(&c);
        let dt = [1e-6, 1e-5][round % 2];
        let cs = with_mindlin(make, &mut rng);
        let g: [Geometry; LANES] = std::array::from_fn(|k| cs[k].0);
        let mut hb: [History; LANES] = std::array::from_fn(|k| cs[k].1);
        let out = batch(law, &t, &g, &mut hb, dt);
        for k in 0..LANES {
            let mut hs = cs[k].1;
            let o = evaluate_with::<PAIR>(law, &t, &g[k], &mut hs, dt);
            assert_eq!(
                bits(&out[k], &hb[k]),
                bits(&o, &hs),
                "round {round} lane {k} {law:?}"
            );
            let f_t = o.force_i - o.force_i.dot(g[k].n) * g[k].n;
            if f_t.length() >= t.c.mu_s * o.fn_elastic * (1.0 - 1e-12) && t.c.mu_s > 0.0 {
                engaged[0] += 1;
            }
            let h0 = &cs[k].1;
            if hertz && h0.started && hs.k_tan_prev > h0.k_tan_prev {
                engaged[1] += 1;
            }
            if law.rolling == Rolling::Cdt && !law.twisting {
                let t_roll = o.torque_i - g[k].r_i.cross(f_t);
                engaged[2 + (t_roll.length() > 1e-9 * o.torque_i.length()) as usize] += 1;
            }
        }
    }
    assert!(engaged.iter().all(|&e| e > 50), "engaged: {engaged:?}");
}

#[test]
fn other_laws_same_bits_as_the_scalar_kernel() {
    every_isa!(S => {
        other_laws_same_bits::<true>(17, contact, |law, t, g, h, dt| {
            let k = Coeffs::splat(&t.k);
            evaluate_all::<S, true>(token(), law, &k, g, &mut h.each_mut(), dt)
        });
    });
}

#[test]
fn walls_other_laws_same_bits_as_the_scalar_kernel() {
    every_isa!(S => {
        other_laws_same_bits::<false>(19, wall_contact, |law, t, g, h, dt| {
            let k = Coeffs::splat(&t.k);
            evaluate_all::<S, false>(token(), law, &k, g, &mut h.each_mut(), dt)
        });
    });
}

#[test]
#[should_panic(expected = "pair indices out of range")]
fn touching_pairs_with_an_index_past_the_arrays_are_refused() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let t = PairTable::new(&coeffs(&mut rng));
    let n = 20;
    let (v, w, r) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n], vec![1e-3; n]);
    // the last lane's second body is one past the end
    let pairs: [(usize, usize); LANES] =
        std::array::from_fn(|k| (k, if k == LANES - 1 { n } else { k + LANES }));
    let d = [DVec3::new(0.0, 0.0, 1.9e-3); LANES];
    let pc = PairConst::new((1e-3, 1e-5, 1e-12), (1e-3, 1e-5, 1e-12));
    let mut h = [History::default(); LANES];
    let law = ContactLaw::default();
    assert!(supports(law));
    evaluate_touching::<_, false>(
        Baseline,
        law,
        &Coeffs::splat(&t.k),
        (&v, &w, &r),
        &pairs,
        &d,
        [3.61e-6; LANES],
        &[&pc; LANES],
        (&mut h.each_mut(), &mut [Audited::default(); LANES]),
        1e-5,
    );
}

/// [`LANES`] contacts from `make`, a started one with a previous Mindlin
/// stiffness (which the Hertz law reads) drawn over four decades.
fn with_mindlin(
    make: fn(&mut ChaCha8Rng) -> (Geometry, History),
    rng: &mut ChaCha8Rng,
) -> Vec<(Geometry, History)> {
    (0..LANES)
        .map(|_| {
            let (g, mut h) = make(rng);
            if h.started {
                h.k_tan_prev = 10f64.powf(rng.random_range(2.0..6.0));
            }
            (g, h)
        })
        .collect()
}

/// The audit at lane width 4 against width 1 over the packed kernel's
/// laws: the same bits of every energy and mechanism, and forces and
/// histories with the bits of the law without the audit.
fn audit_same_bits<S: PackedSet, const PAIR: bool>(
    seed: u64,
    make: fn(&mut ChaCha8Rng) -> (Geometry, History),
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut dissipating = 0;
    for round in 0..2000 {
        let law = ContactLaw {
            normal: NormalModel::Hooke,
            damping: [Damping::Rd, Damping::Nrd][round % 2],
            rolling: [Rolling::Epsd, Rolling::None][(round / 2) % 2],
            bending: [Bending::Rsr, Bending::Ssr, Bending::Objective][(round / 4) % 3],
            twisting: round % 5 != 0,
        };
        let t = PairTable::new(&coeffs(&mut rng));
        let dt = [1e-6, 1e-5][round % 2];
        let cs: Vec<(Geometry, History)> = (0..LANES).map(|_| make(&mut rng)).collect();
        let g: [Geometry; LANES] = std::array::from_fn(|k| cs[k].0);
        let mut hb: [History; LANES] = std::array::from_fn(|k| cs[k].1);
        let mut e = [Audited::default(); LANES];
        let out = evaluate::<S, PAIR, true>(
            token(),
            law,
            &Coeffs::splat(&t.k),
            &g,
            &mut hb.each_mut(),
            dt,
            &mut e,
        );
        for k in 0..LANES {
            let (mut ha, mut hs) = (cs[k].1, cs[k].1);
            let (oa, ea) = evaluate_audited::<PAIR, true>(law, &t, &g[k], &mut ha, dt);
            let ea = ea.expect("audited");
            let o = evaluate_with::<PAIR>(law, &t, &g[k], &mut hs, dt);
            assert_eq!(
                bits(&out[k], &hb[k]),
                bits(&o, &hs),
                "round {round} lane {k}"
            );
            assert_eq!(bits(&oa, &ha), bits(&o, &hs), "round {round} lane {k}");
            let en = |a: &Audited<f64>| {
                let (x, m) = (a.energy.terms(), a.mechanisms.vectors());
                x.into_iter()
                    .chain(m.iter().flat_map(|v| [v.x, v.y, v.z]))
                    .map(f64::to_bits)
                    .collect::<Vec<_>>()
            };
            assert_eq!(en(&e[k]), en(&ea), "round {round} lane {k} {law:?}");
            dissipating += (ea.energy.sliding > 0.0 && ea.energy.normal > 0.0) as usize;
        }
    }
    assert!(dissipating > 1000, "{dissipating}");
}

#[test]
fn audit_same_bits_as_the_scalar_kernel() {
    every_isa!(S => { audit_same_bits::<S, true>(23, contact) });
}

#[test]
fn walls_audit_same_bits_as_the_scalar_kernel() {
    every_isa!(S => { audit_same_bits::<S, false>(29, wall_contact) });
}

/// Random coefficients of `hertz` form whose rolling and twisting
/// stiffness are given as in `like` (the tables of a scenario agree on it).
fn coeffs_like(rng: &mut ChaCha8Rng, hertz: bool, like: Option<&PairCoeffs>) -> PairCoeffs {
    let mut c = if hertz {
        hertz_coeffs(rng)
    } else {
        coeffs(rng)
    };
    c.mu_v = rng.random_range(0.0..3.0);
    c.cdt_threshold = 10f64.powf(rng.random_range(-4.0..1.0));
    if let Some(l) = like {
        c.kr = l.kr.map(|_| 10f64.powf(rng.random_range(2.0..5.0)));
        c.kt = l.kt.map(|_| 10f64.powf(rng.random_range(-3.0..0.0)));
    }
    c
}

/// A batch whose lanes read different tables ([`Coeffs::gather`], as a
/// batch of contacts of several material pairs) over 3,000 batches of
/// every law: each lane has the bits of its contact evaluated alone with
/// its own table, the audit's energies included where the packed kernel
/// runs the law; the Coulomb limit is taken in some lanes and not in others
/// of the same batch.
fn gathered_tables_same_bits<S: PackedSet, const PAIR: bool>(
    seed: u64,
    make: fn(&mut ChaCha8Rng) -> (Geometry, History),
) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut mixed_limits = 0;
    for round in 0..3000 {
        let hertz = round % 4 == 3;
        let law = ContactLaw {
            normal: [NormalModel::Hooke, NormalModel::Hertz][hertz as usize],
            damping: [Damping::Rd, Damping::Nrd][round % 2],
            rolling: [Rolling::Epsd, Rolling::None, Rolling::Cdt, Rolling::Viscous]
                [(round / 2) % 4],
            bending: [Bending::Rsr, Bending::Ssr, Bending::Objective][(round / 8) % 3],
            twisting: round % 5 != 0,
        };
        let first = coeffs_like(&mut rng, hertz, None);
        let tables: Vec<PairTable> = (0..LANES)
            .map(|l| {
                let c = if l == 0 {
                    first
                } else {
                    coeffs_like(&mut rng, hertz, Some(&first))
                };
                PairTable::new(&c)
            })
            .collect();
        let k = Coeffs::gather(std::array::from_fn(|l| &tables[l].k));
        let dt = [1e-6, 1e-5][round % 2];
        let cs = with_mindlin(make, &mut rng);
        let g: [Geometry; LANES] = std::array::from_fn(|l| cs[l].0);
        let mut hb: [History; LANES] = std::array::from_fn(|l| cs[l].1);
        let mut e = [Audited::default(); LANES];
        let out = if supports(law) {
            evaluate::<S, PAIR, true>(token(), law, &k, &g, &mut hb.each_mut(), dt, &mut e)
        } else {
            evaluate_all::<S, PAIR>(token(), law, &k, &g, &mut hb.each_mut(), dt)
        };
        let mut limited = [false; LANES];
        for l in 0..LANES {
            let t = &tables[l];
            let mut hs = cs[l].1;
            let (o, ea) = evaluate_audited::<PAIR, true>(law, t, &g[l], &mut hs, dt);
            assert_eq!(
                bits(&out[l], &hb[l]),
                bits(&o, &hs),
                "round {round} lane {l} {law:?}"
            );
            if supports(law) {
                let en = |a: &Audited<f64>| a.energy.terms().map(f64::to_bits);
                assert_eq!(
                    en(&e[l]),
                    en(&ea.expect("audited")),
                    "round {round} lane {l}"
                );
            }
            let f_t = o.force_i - o.force_i.dot(g[l].n) * g[l].n;
            limited[l] = t.c.mu_s > 0.0 && f_t.length() >= t.c.mu_s * o.fn_elastic * (1.0 - 1e-12);
        }
        mixed_limits += (limited.iter().any(|&x| x) && !limited.iter().all(|&x| x)) as usize;
    }
    assert!(mixed_limits > 300, "{mixed_limits}");
}

#[test]
fn gathered_tables_same_bits_as_each_lane_alone() {
    every_isa!(S => { gathered_tables_same_bits::<S, true>(31, contact) });
}

#[test]
fn walls_gathered_tables_same_bits_as_each_lane_alone() {
    every_isa!(S => { gathered_tables_same_bits::<S, false>(37, wall_contact) });
}

/// A table splatted over the lanes and the same table gathered into every
/// lane are the same coefficients.
#[test]
fn splat_is_gather_of_one_table() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    for hertz in [false, true] {
        let t = PairTable::new(&coeffs_like(&mut rng, hertz, None));
        assert_eq!(Coeffs::<L>::splat(&t.k), Coeffs::gather([&t.k; LANES]));
    }
}
