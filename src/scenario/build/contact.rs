//! The validator of `[contact]` and its `[contact.pp]` / `[contact.wp]`
//! tables: the sub-models, and the stiffness keys each normal model needs.

use super::check::{Check, join, p};
use crate::contact::{self, Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use crate::scenario::schema;

/// What `[contact]` gives the simulation; `law` is `None` when a model name
/// is not allowed (the problem is then recorded).
pub(super) struct ContactValues {
    pub law: Option<ContactLaw>,
    pub pp: PairCoeffs,
    pub wp: PairCoeffs,
}

/// `[contact]` with its pair tables.
pub(super) fn contact(c: &mut Check, k: &schema::Contact) -> ContactValues {
    let normal = c.choice::<NormalModel>(p(&["contact", "normal"]), &k.normal);
    let damping = c.choice::<Damping>(p(&["contact", "damping"]), &k.damping);
    let rolling = c.choice::<Rolling>(p(&["contact", "rolling"]), &k.rolling);
    let bending = c.choice::<Bending>(p(&["contact", "bending"]), &k.bending);
    let mut pp = pair_coeffs(c, "pp", &k.pp);
    let mut wp = pair_coeffs(c, "wp", &k.wp);
    match normal {
        Some(NormalModel::Hooke) => hooke(c, k, &mut pp, &mut wp),
        Some(NormalModel::Hertz) => hertz(c, k, &mut pp, &mut wp),
        None => {}
    }
    rolling_twisting(c, k, &mut pp, &mut wp);
    let law = match (normal, damping, rolling, bending) {
        (Some(normal), Some(damping), Some(rolling), Some(bending)) => Some(ContactLaw {
            normal,
            damping,
            rolling,
            bending,
            twisting: k.twisting,
        }),
        _ => None,
    };
    ContactValues { law, pp, wp }
}

/// `[contact.pp]` or `[contact.wp]`: restitution and friction coefficients.
fn pair_coeffs(c: &mut Check, base: &str, k: &schema::PairKind) -> PairCoeffs {
    let b = p(&["contact", base]);
    let e = c.range(
        join(&b, &["restitution"]),
        k.restitution,
        0.0,
        true,
        1.0,
        "",
    );
    let mut pc = PairCoeffs::hooke(0.0, 0.0, if e > 0.0 && e <= 1.0 { e } else { 1.0 });
    pc.mu_s = c.non_negative(join(&b, &["mu_s"]), k.mu_s, "");
    pc.mu_r = c.non_negative(join(&b, &["mu_r"]), k.mu_r, "");
    pc.mu_t = c.non_negative(join(&b, &["mu_t"]), k.mu_t, "");
    pc.mu_v = c.non_negative(join(&b, &["mu_v"]), k.mu_v, " s/m");
    pc
}

/// Hooke: `kn` and `ks` are required and shared by both pair kinds.
fn hooke(c: &mut Check, k: &schema::Contact, pp: &mut PairCoeffs, wp: &mut PairCoeffs) {
    let why = "when contact.normal = \"hooke\"";
    let kn = c
        .required(p(&["contact", "kn"]), k.kn, why)
        .map(|v| c.positive(p(&["contact", "kn"]), v, " N/m"));
    let ks = c
        .required(p(&["contact", "ks"]), k.ks, why)
        .map(|v| c.non_negative(p(&["contact", "ks"]), v, " N/m"));
    for pc in [pp, wp] {
        pc.kn = kn.unwrap_or(0.0);
        pc.ks = ks.unwrap_or(0.0);
    }
}

/// Hertz: the elastic constants give `E*` and `G*`; `kn` and `ks` are
/// rejected, since the stiffness follows from them.
fn hertz(c: &mut Check, k: &schema::Contact, pp: &mut PairCoeffs, wp: &mut PairCoeffs) {
    let why = "when contact.normal = \"hertz\"";
    let e = c
        .required(p(&["contact", "youngs_modulus"]), k.youngs_modulus, why)
        .map(|v| c.positive(p(&["contact", "youngs_modulus"]), v, " Pa"));
    let nu = c
        .required(p(&["contact", "poisson_ratio"]), k.poisson_ratio, why)
        .map(|v| c.range(p(&["contact", "poisson_ratio"]), v, -1.0, true, 0.5, ""));
    let ew = k
        .wall_youngs_modulus
        .map(|v| c.positive(p(&["contact", "wall_youngs_modulus"]), v, " Pa"));
    let nuw = k.wall_poisson_ratio.map(|v| {
        c.range(
            p(&["contact", "wall_poisson_ratio"]),
            v,
            -1.0,
            true,
            0.5,
            "",
        )
    });
    if let (Some(e), Some(nu)) = (e, nu) {
        let (ew, nuw) = (ew.unwrap_or(e), nuw.unwrap_or(nu));
        pp.e_star = contact::effective_youngs(e, nu, e, nu);
        pp.g_star = contact::effective_shear(e, nu, e, nu);
        wp.e_star = contact::effective_youngs(e, nu, ew, nuw);
        wp.g_star = contact::effective_shear(e, nu, ew, nuw);
    }
    for (key, given) in [("kn", k.kn.is_some()), ("ks", k.ks.is_some())] {
        if given {
            c.bad(p(&["contact", key]), "not used by contact.normal = \"hertz\" (stiffness follows from youngs_modulus and poisson_ratio); remove it");
        }
    }
}

/// The rolling and twisting spring and damping, shared by both pair kinds.
fn rolling_twisting(c: &mut Check, k: &schema::Contact, pp: &mut PairCoeffs, wp: &mut PairCoeffs) {
    let kr = k.kr.map(|v| c.positive(p(&["contact", "kr"]), v, " N/m"));
    let kt =
        k.kt.map(|v| c.positive(p(&["contact", "kt"]), v, " N m/rad"));
    let eta_r = c.non_negative(p(&["contact", "eta_r"]), k.eta_r, "");
    let thr = c.non_negative(p(&["contact", "cdt_threshold"]), k.cdt_threshold, " rad/s");
    for pc in [pp, wp] {
        pc.kr = kr;
        pc.kt = kt;
        pc.eta_r = eta_r;
        pc.cdt_threshold = thr;
    }
}
