//! Fuzzing of the scene reader (issue 12): random bytes, the shipped scenes with random byte
//! edits, and the shipped scenes with one value (a number, a string, a whole table) replaced
//! by a random TOML value, including the numbers a scene must refuse (NaN, ±inf, −0, huge
//! and tiny magnitudes, the integer extremes).
//!
//! A case passes when reading and checking the text (`SceneFile::parse`, then
//! `SceneFile::check`, which builds the simulation) returns, with a scene or an error, and
//! never panics. A panic inside is reported by proptest with the shrunk input. The run
//! length is kept short so that an accepted scene is only built, never run: a scene that
//! builds went through every check the runner has.
//!
//! The cases run in the normal test suite (`cargo test -p dem-cli --test scene_fuzz`):
//! 96 per kind, a few seconds; `PROPTEST_CASES=10000` runs a longer campaign.

use dem_cli::SceneFile;
use proptest::prelude::*;
use toml::{Table, Value};

/// The shipped scenes, small enough to build in milliseconds.
const SCENES: [&str; 3] = [
    include_str!("../../../scenes/default.toml"),
    include_str!("../../../scenes/glued_nuts.toml"),
    include_str!("../../../scenes/biaxial.toml"),
];

/// Reads and checks `text`; `Ok` or `Err`, the outcome does not matter, a panic does.
fn read_and_check(text: &str) {
    if let Ok(file) = SceneFile::parse(text, None) {
        let _ = file.check();
    }
}

/// Random TOML values: every kind, and the numbers at the edges of what a scene holds.
fn toml_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        any::<i64>().prop_map(Value::Integer),
        (-3i64..300).prop_map(Value::Integer),
        prop::sample::select(vec![
            i64::MAX,
            i64::MIN,
            u32::MAX as i64,
            1 << 40,
            1_000_000_000,
        ])
        .prop_map(Value::Integer),
        any::<f64>().prop_map(Value::Float),
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            -1.0,
            1e308,
            -1e308,
            f64::MIN_POSITIVE,
            5e-324,
            1e-300,
            1e300,
        ])
        .prop_map(Value::Float),
        any::<bool>().prop_map(Value::Boolean),
        "[a-z_]{0,12}".prop_map(Value::String),
        Just(Value::String("estimate".into())),
    ];
    leaf.prop_recursive(2, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..3).prop_map(Value::Array),
            prop::collection::vec(("[a-z_]{1,8}", inner), 0..3)
                .prop_map(|kv| Value::Table(kv.into_iter().collect())),
        ]
    })
}

/// The number of values in `table`, counting every table, array and leaf below it.
fn node_count(table: &Table) -> usize {
    fn count(v: &Value) -> usize {
        1 + match v {
            Value::Table(t) => t.values().map(count).sum(),
            Value::Array(a) => a.iter().map(count).sum(),
            _ => 0,
        }
    }
    table.values().map(count).sum()
}

/// Replaces the value number `k` (in the order of [`node_count`]) by `with`.
fn replace_node(table: &mut Table, mut k: usize, with: &Value) {
    fn walk(v: &mut Value, k: &mut usize, with: &Value) -> bool {
        if *k == 0 {
            *v = with.clone();
            return true;
        }
        *k -= 1;
        match v {
            Value::Table(t) => t.iter_mut().any(|(_, c)| walk(c, k, with)),
            Value::Array(a) => a.iter_mut().any(|c| walk(c, k, with)),
            _ => false,
        }
    }
    for (_, v) in table.iter_mut() {
        if walk(v, &mut k, with) {
            return;
        }
    }
}

/// `text` parsed as a TOML table, with its run shortened to a few steps.
fn sample(text: &str) -> Table {
    let mut table: Table = text.parse().expect("a shipped scene is TOML");
    if let Some(Value::Table(run)) = table.get_mut("run") {
        run.remove("time");
        run.insert("steps".into(), Value::Integer(3));
    }
    table
}

/// The text of every sample, shortened: the fuzz cases start from it.
#[test]
fn the_shortened_samples_are_valid_scenes() {
    for text in SCENES {
        let shortened = toml::to_string(&sample(text)).unwrap();
        let file = SceneFile::parse(&shortened, None).unwrap();
        assert_eq!(file.check().unwrap().steps, 3);
    }
}

/// Absurd sizes are refused before anything is allocated (the fuzzing found that a count
/// of 10¹¹ polygons, or a lattice spacing of 1e-300 m, asked for memory until the machine
/// ran out).
#[test]
fn a_specimen_beyond_the_runners_limit_is_refused_by_its_key() {
    let cases = [
        (
            "count = 120\n",
            "count = 100000000000\n",
            "specimen.random_polygons.count",
        ),
        ("lines = 5\n", "lines = 5000000\n", "specimen.hexagons"),
        (
            "spacing = 0.0101\n",
            "spacing = 1e-300\n",
            "specimen.random_lattice.spacing",
        ),
    ];
    for (from, to, key) in cases {
        let base = SCENES
            .iter()
            .find(|s| s.contains(from))
            .expect("a shipped scene has the key");
        let text = base.replacen(from, to, 1);
        let err = SceneFile::parse(&text, None).unwrap().check().unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains(key) && msg.contains("particles"), "{msg}");
    }
}

/// Every value of the default scene replaced in turn by each number a scene must refuse
/// or hold at its edge: nothing panics, and the replacements reach the value checks (the
/// random cases below mostly stop at the parser).
#[test]
fn every_value_replaced_by_an_edge_number_never_panics() {
    let edges = [
        Value::Float(f64::NAN),
        Value::Float(f64::INFINITY),
        Value::Float(-1.0),
        Value::Float(0.0),
        Value::Float(1e300),
        Value::Integer(0),
        Value::Integer(i64::MAX),
    ];
    let base = sample(SCENES[0]);
    let (mut parsed, mut refused) = (0, 0);
    for k in 0..node_count(&base) {
        for with in &edges {
            let mut table = base.clone();
            replace_node(&mut table, k, with);
            let Ok(text) = toml::to_string(&table) else {
                continue;
            };
            if let Ok(file) = SceneFile::parse(&text, None) {
                parsed += 1;
                refused += usize::from(file.check().is_err());
            }
        }
    }
    // About 40 values × 7 numbers: most numbers parse where a number stands, and most of
    // those are out of range.
    assert!(
        parsed > 100 && refused > 50,
        "parsed {parsed}, refused {refused}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Random bytes, read as text.
    #[test]
    fn random_bytes_never_panic(raw in prop::collection::vec(any::<u8>(), 0..400)) {
        read_and_check(&String::from_utf8_lossy(&raw));
    }

    /// A shipped scene with up to four bytes replaced, inserted or deleted.
    #[test]
    fn byte_edits_never_panic(
        which in 0..SCENES.len(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..5),
    ) {
        let mut bytes = toml::to_string(&sample(SCENES[which])).unwrap().into_bytes();
        for (at, byte, kind) in edits {
            if bytes.is_empty() {
                break;
            }
            let i = at.index(bytes.len());
            match kind {
                0 => bytes[i] = byte,
                1 => bytes.insert(i, byte),
                _ => {
                    bytes.remove(i);
                }
            }
        }
        read_and_check(&String::from_utf8_lossy(&bytes));
    }

    /// A shipped scene with one value replaced by a random TOML value.
    #[test]
    fn one_value_replaced_never_panics(
        which in 0..SCENES.len(),
        node in any::<prop::sample::Index>(),
        with in toml_value(),
    ) {
        let mut table = sample(SCENES[which]);
        let k = node.index(node_count(&table));
        replace_node(&mut table, k, &with);
        // A value TOML cannot write (a table inside an inline array, say) is skipped: the
        // reader never sees such a file.
        if let Ok(text) = toml::to_string(&table) {
            read_and_check(&text);
        }
    }
}
