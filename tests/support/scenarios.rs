//! Scenario texts shared by the command-line and input-checking tests.
//! Tests assert line:column places in these texts: an edit that moves a
//! line moves the places they expect.

/// The paper's 60 rpm drum, as shipped.
pub const DRUM: &str = include_str!("../../scenarios/drum-60.toml");

/// A chute: a disk face at z = 0.1 m feeding 0.5 kg/s downwards onto a
/// floor from 0 to 0.3 s, an outflow taking what rolls past x = 0.05 m.
pub const FEED: &str = r#"[run]
duration = 0.5
dt = 1.5e-5
seed = 3

[contact]
kn = 2000.0
ks = 1000.0

[contact.pp]
restitution = 0.5
mu_s = 0.5

[contact.wp]
restitution = 0.5
mu_s = 0.5

[output]
series_interval = 0.05
frame_interval = 0.25

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[inflows]]
name = "feed"
density = 2500.0
mass_rate = 0.5
start = 0.0
stop = 0.3
velocity = [0.0, 0.0, -1.0]
radius = { distribution = "uniform", min = 0.002, max = 0.0025 }
face = { kind = "disk", center = [0.0, 0.0, 0.1], normal = [0.0, 0.0, -1.0], radius = 0.03 }

[[outflows]]
name = "edge"
region = { kind = "box", min = [0.05, -1.0, -1.0], max = [1.0, 1.0, 1.0] }
"#;

/// A small box of 40 spheres falling onto a floor for 0.02 s, with sliding,
/// rolling and twisting friction between particles and sliding on the floor.
pub const BOX: &str = r#"[run]
duration = 0.02
dt = 2e-5

[contact]
kn = 1.0e4
ks = 3.0e3
eta_r = 1.0

[contact.pp]
restitution = 0.5
mu_s = 0.5
mu_r = 0.1
mu_t = 0.1

[contact.wp]
restitution = 0.5
mu_s = 0.5

[output]
series_interval = 0.005
frame_interval = 0.01

[[particles]]
count = 40
density = 2500.0
radius = { distribution = "uniform", min = 0.004, max = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.0], max = [0.1, 0.1, 0.1] }

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;

/// `text` with the first `from` replaced by `to`; asserts that `from` is
/// there, so that an edit cannot silently miss.
pub fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} is not in the scenario");
    text.replacen(from, to, 1)
}

/// [`BOX`] with the edits applied in turn ([`edit`]).
pub fn box_with(edits: &[(&str, &str)]) -> String {
    edits
        .iter()
        .fold(BOX.to_string(), |t, (from, to)| edit(&t, from, to))
}

/// A small furnace: a 0.1 m throat charged with a coke batch then an ore
/// batch, two rings each, through a 0.08 m chute at 120 rpm (0.5 s a turn).
pub const FURNACE: &str = r#"[run]
duration = 1.5
dt = 8e-6
seed = 2

[contact]
kn = 2.0e4
ks = 5.7e3

[contact.pp]
restitution = 0.4
mu_s = 0.6
mu_r = 0.1
mu_t = 0.1

[contact.wp]
restitution = 0.4
mu_s = 0.5
mu_r = 0.1
mu_t = 0.1

[output]
series_interval = 0.05
frame_interval = 0.25

[[materials]]
name = "coke"
density = 1050.0

[[materials]]
name = "ore"
density = 3500.0

[[materials]]
name = "steel"

[furnace]
throat_radius = 0.1
throat_height = 0.1
material = "steel"

[furnace.chute]
length = 0.08
width = 0.045
pivot_height = 0.16
rpm = 120.0
azimuth = 30.0
tilt_speed = 100.0
material = "steel"

[furnace.feeder]
radius = 0.018
length = 0.04
gap = 0.01

[[furnace.batches]]
name = "coke"
material = "coke"
mass = 0.03
radius = { distribution = "uniform", min = 0.003, max = 0.0035 }
rings = [{ tilt = 40.0, rotations = 0.5 }, { tilt = 30.0, rotations = 0.5 }]

[[furnace.batches]]
name = "ore"
material = "ore"
mass = 0.05
radius = { distribution = "uniform", min = 0.0025, max = 0.003 }
gap = 0.05
rings = [{ tilt = 35.0, rotations = 0.5 }, { tilt = 25.0, rotations = 0.5 }]
"#;
