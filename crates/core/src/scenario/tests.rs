//! Unit tests of scenario loading: defaults, merging, overrides, field checks, round trip.

use super::*;

fn load(text: &str, overrides: &[&str]) -> Result<Scenario, ScenarioError> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::from_toml("test", "test.toml", text, &overrides)
}

#[test]
fn every_builtin_loads_and_names_itself() {
    for b in builtin::BUILTIN {
        let s = Scenario::load(b.key, &[]).unwrap_or_else(|e| panic!("{}: {e}", b.key));
        assert_eq!(s.slug, b.key);
        assert!(s.file.description.is_some(), "{} has no description", b.key);
        assert!(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(format!("../../assets/scenarios/{}.toml", b.key))
                .is_file()
        );
    }
}

#[test]
fn a_name_alone_gives_the_paper_flat_case() {
    let s = load("name = \"only a name\"", &[]).expect("loads");
    let flat = Scenario::load("paper-flat", &[]).expect("builtin");
    assert_eq!(s.config, flat.config);
    assert_eq!(s.duration_s, 40.0);
    assert_eq!(s.steps, 40_000);
}

#[test]
fn name_is_required() {
    let err = load("[terrain]\nslope = 0.1", &[]).expect_err("no name");
    assert!(err.to_string().contains("name"), "{err}");
}

#[test]
fn partial_tables_merge_onto_defaults() {
    let s = load(
        "name = \"n\"\n[robot]\nmass = 30.0\n[terrain]\nslope = 0.1",
        &[],
    )
    .expect("loads");
    assert_eq!(s.config.plant.mass_kg, 30.0);
    assert_eq!(
        s.config.plant.inertia_kg_m2, 3.46,
        "unspecified robot fields keep the default"
    );
    assert_eq!(s.config.plant.slope_rad, 0.1);
    assert_eq!(s.config.plant.friction, 1.0);
}

#[test]
fn a_reference_axis_replaces_the_default_whole() {
    let s = load(
        "name = \"n\"\n[reference]\nx = { sin = [[1.0, 0.5, 0.0]] }",
        &[],
    )
    .expect("loads");
    assert!(
        s.config.reference.x.poly.is_empty(),
        "poly of the default must not leak into a new axis"
    );
    assert_eq!(s.config.reference.x.sines.len(), 1);
    assert_eq!(s.config.reference.y.poly, vec![2.0, 0.0, 0.01]);
}

#[test]
fn overrides_apply_in_order_and_parse_toml_or_strings() {
    let s = load(
        "name = \"n\"",
        &[
            "terrain.slope=0.2",
            "controller.k=[100,100,100]",
            "controller.regressor=printed",
            "terrain.slope=0.25",
            "reference.phi.sin=[[0.1, 1.0, 0.0]]",
        ],
    )
    .expect("loads");
    assert_eq!(s.config.plant.slope_rad, 0.25);
    assert_eq!(s.config.controller.gains.k, Vector3::repeat(100.0));
    assert_eq!(s.config.controller.regressor, RegressorVariant::Printed);
    assert_eq!(s.config.reference.phi.sines.len(), 1);
    assert_eq!(
        s.config.reference.phi.poly,
        vec![0.0],
        "setting sin keeps the axis's poly"
    );
}

#[test]
fn unknown_fields_name_the_nearest_valid_one() {
    let err = load("name = \"n\"\n[robot]\nmas = 3.0", &[]).expect_err("unknown");
    let text = err.to_string();
    assert!(text.contains("robot.mas`"), "{text}");
    assert!(text.contains("did you mean `robot.mass`"), "{text}");
    let err = load("name = \"n\"", &["terain.slope=0.1"]).expect_err("unknown");
    assert!(err.to_string().contains("did you mean `terrain`"), "{err}");
    let err = load("name = \"n\"", &["controller.gama=[1,1,1,1,1,1,1]"]).expect_err("unknown");
    assert!(
        err.to_string().contains("did you mean `controller.gamma`"),
        "{err}"
    );
    let err = load(
        "name = \"n\"\n[reference]\nx = { poly = [1.0], sine = [] }",
        &[],
    )
    .expect_err("unknown");
    assert!(
        err.to_string().contains("did you mean `reference.x.sin`"),
        "{err}"
    );
}

#[test]
fn wrong_types_name_the_field() {
    let err = load("name = \"n\"\n[robot]\nmass = \"heavy\"", &[]).expect_err("type");
    let text = err.to_string();
    assert!(text.starts_with("robot.mass:"), "{text}");
    let err = load("name = \"n\"\n[controller]\nk = [1.0, 2.0]", &[]).expect_err("length");
    assert!(err.to_string().starts_with("controller.k:"), "{err}");
    let err = load("name = \"n\"", &["robot.coriolis=wrong"]).expect_err("variant");
    assert!(err.to_string().contains("exact"), "{err}");
}

#[test]
fn malformed_set_is_explained() {
    let err = load("name = \"n\"", &["terrain.slope"]).expect_err("no =");
    assert!(err.to_string().contains("KEY=VALUE"), "{err}");
    let err = load("name = \"n\"", &["robot.mass.x=1"]).expect_err("value has no fields");
    assert!(err.to_string().contains("robot.mass"), "{err}");
}

#[test]
fn schema_field_list_matches_the_structs() {
    // A file that sets every leaf in FIELDS must deserialize: catches a field added to one but not the other.
    let full = r#"
name = "n"
description = "d"
[robot]
mass = 20.0
inertia = 3.46
half_width = 0.4
half_length = 0.6
cog = [0.0, 0.0]
wheel_radius = 0.1
coriolis = "exact"
moment_arm = 0.7
[terrain]
slope = 0.0
friction = 1.0
gravity = 9.81
[controller]
lambda = [1.0, 1.0, 1.0]
k = [1.0, 1.0, 1.0]
gamma = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
theta0 = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
regressor = "matched"
adapt = true
adaptation = "projection"
theta_min = [0.0, 0.0, -40.0, -60.0, -50.0, -20.0, -30.0]
theta_max = [100.0, 52.0, 40.0, 60.0, 50.0, 20.0, 30.0]
sigma = 0.01
eta = 1.0
freeze_when_saturated = false
allocation = "min-max"
allocation_weights = [1.0, 1.0, 1.0, 1.0]
[initial]
pose = [0.0, 0.0, 0.0]
velocity = [0.0, 0.0, 0.0]
[reference]
x = { poly = [0.0], sin = [[1.0, 1.0, 0.0]] }
y = { poly = [0.0], sin = [[1.0, 1.0, 0.0]] }
phi = { poly = [0.0], sin = [[1.0, 1.0, 0.0]] }
[sim]
duration = 1.0
dt = 0.001
integrator = "dopri5"
rtol = 1e-8
atol = 1e-10
[compare]
label = "c"
set = {}
[[events]]
at = 0.5
impulse = [1.0, 0.0, 0.0]
"#;
    let table: Table = full.parse().expect("toml");
    fn leaves(prefix: &str, t: &Table, out: &mut Vec<String>) {
        for (k, v) in t {
            let path = join(prefix, k);
            out.push(path.clone());
            // `compare.set` is a free table of dotted paths, not part of the schema.
            if let Value::Table(inner) = v
                && path != "compare.set"
            {
                leaves(&path, inner, out);
            }
        }
    }
    let mut paths = Vec::new();
    leaves("", &table, &mut paths);
    let mut listed: Vec<String> = schema::FIELDS.iter().map(|(p, _)| p.to_string()).collect();
    paths.sort();
    listed.sort();
    assert_eq!(paths, listed, "FIELDS and the test file disagree");
    load(full, &[]).expect("a file with every field loads");
}

#[test]
fn to_toml_round_trips() {
    for b in builtin::BUILTIN {
        let s = Scenario::load(b.key, &["terrain.friction=0.9".to_string()]).expect("loads");
        let text = s.to_toml().expect("serializes");
        let back = Scenario::from_toml(b.key, "round trip", &text, &[]).expect("reloads");
        assert_eq!(back.config, s.config, "{}", b.key);
        assert_eq!(back.file, s.file, "{}", b.key);
    }
}

#[test]
fn timing_must_be_whole_steps() {
    let err = load("name = \"n\"\n[sim]\nduration = 1.0005", &[]).expect_err("not whole");
    assert!(
        err.to_string().starts_with("sim.duration = 1.0005"),
        "{err}"
    );
    let err = load("name = \"n\"\n[sim]\ndt = 0.0", &[]).expect_err("dt");
    assert!(err.to_string().starts_with("sim.dt = 0"), "{err}");
    let err = load("name = \"n\"\n[sim]\nduration = -1.0", &[]).expect_err("duration");
    assert!(err.to_string().starts_with("sim.duration = -1"), "{err}");
}

#[test]
fn steep_slope_beyond_friction_is_warned_not_refused() {
    let s = load("name = \"n\"\n[terrain]\nslope = 0.5\nfriction = 0.3", &[]).expect("allowed");
    let warnings = s.warnings();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("terrain.slope"), "{}", warnings[0]);
    assert!(load("name = \"n\"", &[]).expect("ok").warnings().is_empty());
}

#[test]
fn whole_steps_are_judged_in_steps_not_seconds() {
    let err =
        load("name = \"n\"\n[sim]\ndt = 3e-11\nduration = 1e-10", &[]).expect_err("3.33 steps");
    assert!(err.to_string().contains("3.33"), "{err}");
    let s = load("name = \"n\"\n[sim]\ndt = 3e-11\nduration = 3e-10", &[]).expect("10 steps");
    assert_eq!(s.steps, 10);
    let s = load("name = \"n\"\n[sim]\ndt = 0.1\nduration = 0.3", &[]).expect("0.3/0.1 rounds");
    assert_eq!(s.steps, 3);
}

#[test]
fn choice_fields_list_their_words_and_match_the_enums() {
    for (field, words) in schema::CHOICES {
        for word in *words {
            let set = format!("{field}=\"{word}\"");
            let s = load("name = \"n\"", &[&set]).unwrap_or_else(|e| panic!("{set}: {e}"));
            let text = s.to_toml().expect("toml");
            assert!(text.contains(&format!("\"{word}\"")), "{set} round-trips");
        }
        let err = load("name = \"n\"", &[&format!("{field}=1.5")]).expect_err("a number");
        let text = err.to_string();
        assert!(
            text.starts_with(&format!("{field} = 1.5: must be one of")),
            "{text}"
        );
        for word in *words {
            assert!(text.contains(&format!("\"{word}\"")), "{text}");
        }
    }
}

#[test]
fn the_field_the_user_changed_is_blamed() {
    let off_centre = "name = \"n\"\n[robot]\ncog = [0.1, 0.1]";
    let err = load(off_centre, &["robot.mass=1000"]).expect_err("inertia too small");
    let ScenarioError::Param(p) = err else {
        panic!("a range error")
    };
    assert_eq!(p.field, "robot.mass");
    assert!(p.allowed.contains("robot.inertia = 3.46"), "{}", p.allowed);
    // In a file that moves the CoG and sets the mass, one of those is blamed, not the inertia it never set.
    let err = load(&format!("{off_centre}\nmass = 1000.0"), &[]).expect_err("inertia too small");
    let text = err.to_string();
    assert!(
        text.starts_with("robot.mass = 1000") || text.starts_with("robot.cog = [0.1, 0.1]"),
        "{text}"
    );
    // Changing the inertia itself blames the inertia, even when the file set the mass.
    let err = load(
        &format!("{off_centre}\nmass = 30.0"),
        &["robot.inertia=0.001"],
    )
    .expect_err("inertia too small");
    assert!(
        err.to_string().starts_with("robot.inertia = 0.001"),
        "{err}"
    );
    // The file set the inertia too: the check's own field.
    let err = load(&format!("{off_centre}\nmass = 1000.0\ninertia = 3.0"), &[])
        .expect_err("all in the file");
    assert!(err.to_string().starts_with("robot.inertia = 3"), "{err}");
}

#[test]
fn a_table_given_for_a_value_is_a_type_error_not_an_unknown_field() {
    let err = load("name = \"n\"", &["robot.mass={a=1}"]).expect_err("a table");
    let text = err.to_string();
    assert!(text.starts_with("robot.mass: invalid type: map"), "{text}");
    assert!(!text.contains("valid here"), "{text}");
    let err = load("[robot]\nmass = 2.0", &[]).expect_err("no name");
    assert!(err.to_string().starts_with("missing field `name`"), "{err}");
}

#[test]
fn a_setting_names_elements_by_the_same_path_grammar_as_a_sweep() {
    let s = Scenario::load("paper-flat", &["controller.k[1]=99".into()]).expect("one element");
    assert_eq!(s.file.controller.k, [80.0, 99.0, 80.0]);
    let s = Scenario::load("paper-flat", &["controller.k[*]=50".into()]).expect("every element");
    assert_eq!(s.file.controller.k, [50.0, 50.0, 50.0]);
    let s = Scenario::load(
        "paper-flat",
        &[
            "reference.x.sin=[[0.1, 0.5, 0.0]]".into(),
            "reference.x.sin[0][1]=0.25".into(),
        ],
    )
    .expect("a list of lists");
    assert_eq!(s.file.reference.x.sin, [[0.1, 0.25, 0.0]]);
    // Later settings compose on earlier ones, element by element.
    let s = Scenario::load(
        "paper-flat",
        &["controller.k[0]=10".into(), "controller.k[2]=30".into()],
    )
    .expect("two elements");
    assert_eq!(s.file.controller.k, [10.0, 80.0, 30.0]);
    for (setting, says) in [
        (
            "controller.k[3]=1",
            "controller.k: has 3 elements; index 3 is beyond them",
        ),
        (
            "robot.mass[0]=1",
            "robot.mass: is not a list, so it takes no index",
        ),
        ("robot[0]=1", "robot: is a table, so it takes no index"),
        ("controller.k[x]=1", "index `x` is not a whole number or *"),
        ("controller..k=1", "a key is empty"),
    ] {
        let err = Scenario::load("paper-flat", &[setting.into()]).expect_err(setting);
        let text = crate::error_text(&err);
        assert!(
            text.contains(says) && text.contains(setting),
            "{setting}: {text}"
        );
    }
    // A setting keeps the words it was written in (labels and manifests repeat them).
    let setting = Setting::set("controller.k=[20,20,20]").expect("parses");
    assert_eq!(setting.text(), "controller.k=[20,20,20]");
    assert_eq!(setting.path.to_string(), "controller.k");
}
