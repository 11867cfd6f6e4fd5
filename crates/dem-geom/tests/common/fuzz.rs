//! Fuzzing of serde readers with proptest, shared by the `serde_fuzz.rs` tests of the
//! crates (included with `#[path]`): random bytes, valid JSON with random byte edits, and
//! valid JSON with one field (or one element, or a whole sub-object) replaced by a random
//! JSON value or a raw literal JSON numbers cannot hold (`NaN`, `1e400`).
//!
//! A reader passes if it never panics and everything it accepts passes the type's own
//! check, given as a closure returning `Err(reason)` for an invalid value.
#![allow(dead_code)]

use proptest::prelude::*;
use serde::{Serialize, de::DeserializeOwned};
use serde_json::{Value, json};

/// One fuzz case: the three inputs built from it are all tried.
#[derive(Clone, Debug)]
pub struct Case {
    /// Random bytes.
    pub raw: Vec<u8>,
    /// Which valid sample the other two inputs start from (modulo the number of samples).
    pub sample: usize,
    /// Byte edits of the sample's JSON: (position, byte, 0 replace / 1 insert / 2 delete).
    pub edits: Vec<(usize, u8, u8)>,
    /// Which node of the sample's JSON tree is replaced (modulo the number of nodes).
    pub node: usize,
    /// Its replacement.
    pub replacement: Replacement,
}

/// What replaces a node.
#[derive(Clone, Debug)]
pub enum Replacement {
    /// A JSON value.
    Value(Value),
    /// The node's own number times a factor (a negative, a zero, a huge or a tiny one).
    Scaled(f64),
    /// A literal spliced into the text that no JSON number holds.
    Raw(&'static str),
}

/// Random JSON values: numbers of every kind, null (how serde_json writes NaN), booleans,
/// strings, arrays, objects.
pub fn json_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<f64>().prop_map(|x| if x.is_finite() { json!(x) } else { Value::Null }),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        // Small counts and indices, where a reader's bounds live.
        (0..300u32).prop_map(Value::from),
        prop::sample::select(vec![
            0.0,
            -0.0,
            -1.0,
            1.0,
            0.5,
            1e308,
            -1e308,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1e-300,
            1e300,
            4294967296.0,
        ])
        .prop_map(|x| json!(x)),
        Just(json!(u64::MAX)),
        Just(json!(i64::MIN)),
        "[a-zA-Z_]{0,12}".prop_map(Value::from),
        Just(json!("NaN")),
        Just(json!("inf")),
    ];
    leaf.prop_recursive(2, 8, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec(("[a-z_]{1,8}", inner), 0..3)
                .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

pub fn replacement() -> impl Strategy<Value = Replacement> {
    prop_oneof![
        4 => json_value().prop_map(Replacement::Value),
        // Small counts and indices, where a reader's bounds live.
        2 => (0..300u32).prop_map(|k| Replacement::Value(Value::from(k))),
        2 => prop::sample::select(vec![-1.0, 0.0, -0.0, 1e-300, 1e300, -1e300, 1.0 + 1e-15, 1.0 - 1e-15, 2.0, 0.5, -1e-300])
            .prop_map(Replacement::Scaled),
        1 => prop::sample::select(vec!["NaN", "-Infinity", "Infinity", "1e400", "-1e400", "1e-400", "00", "-", "1.", "\"\\ud800\"", "18446744073709551616"])
            .prop_map(Replacement::Raw),
    ]
}

pub fn case() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(any::<u8>(), 0..200),
        any::<usize>(),
        prop::collection::vec((any::<usize>(), any::<u8>(), 0..3u8), 1..4),
        any::<usize>(),
        replacement(),
    )
        .prop_map(|(raw, sample, edits, node, replacement)| Case {
            raw,
            sample,
            edits,
            node,
            replacement,
        })
}

/// A step into a JSON tree.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every node of the tree (the root excluded), as paths.
fn nodes(v: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                path.push(Step::Key(k.clone()));
                out.push(path.clone());
                nodes(c, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                path.push(Step::Index(i));
                out.push(path.clone());
                nodes(c, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn node_mut<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// A marker no sample contains, replaced by a raw literal after serialising.
const MARK: &str = "\u{1}raw-literal\u{1}";

/// The sample's JSON with the chosen node replaced (the sample itself if it has no nodes).
pub fn with_replaced_node(sample: &str, node: usize, r: &Replacement) -> String {
    let mut v: Value = serde_json::from_str(sample).expect("samples are valid JSON");
    let mut all = Vec::new();
    nodes(&v, &mut Vec::new(), &mut all);
    if all.is_empty() {
        return sample.to_string();
    }
    let target = node_mut(&mut v, &all[node % all.len()]);
    let mut raw = None;
    *target = match r {
        Replacement::Value(x) => x.clone(),
        Replacement::Scaled(f) => match target.as_f64() {
            Some(x) if (x * f).is_finite() => json!(x * f),
            _ => Value::Null,
        },
        Replacement::Raw(lit) => {
            raw = Some(*lit);
            Value::from(MARK)
        }
    };
    let text = serde_json::to_string(&v).unwrap();
    match raw {
        Some(lit) => text.replace(&format!("\"{MARK}\""), lit),
        None => text,
    }
}

/// The sample's bytes with the edits applied.
pub fn with_edits(sample: &str, edits: &[(usize, u8, u8)]) -> Vec<u8> {
    let mut b = sample.as_bytes().to_vec();
    for &(at, byte, kind) in edits {
        let len = b.len();
        match kind {
            0 if len > 0 => b[at % len] = byte,
            1 => b.insert(at % (len + 1), byte),
            2 if len > 0 => {
                b.remove(at % len);
            }
            _ => {}
        }
    }
    b
}

/// The JSON of each sample.
pub fn samples<T: Serialize>(values: &[T]) -> Vec<String> {
    values
        .iter()
        .map(|v| serde_json::to_string(v).unwrap())
        .collect()
}

/// Feeds one input to the reader: an error is fine, an accepted value must pass `valid`.
pub fn read_one<T: DeserializeOwned + std::fmt::Debug>(
    what: &str,
    input: &[u8],
    valid: &impl Fn(&T) -> Result<(), String>,
) -> Result<bool, TestCaseError> {
    match serde_json::from_slice::<T>(input) {
        Err(_) => Ok(false),
        Ok(v) => {
            if let Err(reason) = valid(&v) {
                return Err(TestCaseError::fail(format!(
                    "{what}: accepted an invalid {}: {reason}\n  input: {}\n  value: {v:?}",
                    std::any::type_name::<T>(),
                    String::from_utf8_lossy(input)
                )));
            }
            Ok(true)
        }
    }
}

/// Runs the three inputs of `case` through the reader of `T`.
pub fn fuzz<T: DeserializeOwned + std::fmt::Debug>(
    samples: &[String],
    case: &Case,
    valid: impl Fn(&T) -> Result<(), String>,
) -> Result<(), TestCaseError> {
    read_one::<T>("random bytes", &case.raw, &valid)?;
    let sample = &samples[case.sample % samples.len()];
    // The sample itself must be read back (else the test fuzzes nothing).
    prop_assert!(
        read_one::<T>("sample", sample.as_bytes(), &valid)?,
        "the sample {sample} is refused"
    );
    read_one::<T>("edited bytes", &with_edits(sample, &case.edits), &valid)?;
    let replaced = with_replaced_node(sample, case.node, &case.replacement);
    read_one::<T>("one node replaced", replaced.as_bytes(), &valid)?;
    Ok(())
}

/// `Ok` if every number is finite.
pub fn finite(name: &str, values: &[f64]) -> Result<(), String> {
    match values.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("{name} holds {x}")),
        None => Ok(()),
    }
}
