//! Field paths (`robots[0].robot.contact.friction_coefficient`, `task.mpc.horizon`) and setting
//! a value at a path in a serde tree of a typed file.
//!
//! The tree is the `serde_json::Value` the typed scene or robot serialises to, so it holds every
//! field, defaults included; an enum's variant (`task: Racing(..)`) is a one-key object that a
//! path steps through without naming it (`task.mpc` finds `mpc` inside `Racing`).

use serde_json::Value;

/// One element of a path: a field name and optional list indices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segment {
    /// The field name.
    pub name: String,
    /// Indices applied after the field, in order (`a[1][2]`).
    pub index: Vec<usize>,
}

/// Parses a dotted path with `[i]` indices.
pub fn parse_path(path: &str) -> Result<Vec<Segment>, String> {
    if path.is_empty() {
        return Err("the field path is empty".into());
    }
    path.split('.')
        .map(|part| parse_segment(part, path))
        .collect()
}

fn parse_segment(part: &str, path: &str) -> Result<Segment, String> {
    let bad = || format!("`{path}` is not a field path (expected names like `a.b[0].c`)");
    let (name, mut rest) = match part.find('[') {
        Some(i) => (&part[..i], &part[i..]),
        None => (part, ""),
    };
    if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(bad());
    }
    let mut index = Vec::new();
    while !rest.is_empty() {
        let close = rest.find(']').ok_or_else(bad)?;
        if !rest.starts_with('[') {
            return Err(bad());
        }
        index.push(rest[1..close].parse::<usize>().map_err(|_| bad())?);
        rest = &rest[close + 1..];
    }
    Ok(Segment {
        name: name.to_string(),
        index,
    })
}

/// Steps into the variant of an externally tagged enum (a one-key object whose key starts with
/// an upper-case letter) unless `name` is that key.
fn through_variant<'a>(v: &'a mut Value, name: &str) -> &'a mut Value {
    let key = match &*v {
        Value::Object(m) if m.len() == 1 => m
            .keys()
            .next()
            .filter(|k| *k != name && k.starts_with(|c: char| c.is_ascii_uppercase()))
            .cloned(),
        _ => None,
    };
    match key {
        Some(k) => &mut v[k.as_str()],
        None => v,
    }
}

/// The slot at `path` in `tree`, or an error naming the first element that does not exist.
pub fn slot<'a>(tree: &'a mut Value, path: &[Segment]) -> Result<&'a mut Value, String> {
    let mut here = tree;
    let mut done = String::new();
    for seg in path {
        here = through_variant(here, &seg.name);
        let so_far = if done.is_empty() {
            seg.name.clone()
        } else {
            format!("{done}.{}", seg.name)
        };
        here = match here {
            Value::Object(m) => m
                .get_mut(&seg.name)
                .ok_or_else(|| format!("there is no field `{so_far}`"))?,
            _ => return Err(format!("`{done}` has no fields, so no `{so_far}`")),
        };
        done = so_far;
        for &i in &seg.index {
            let len = match here {
                Value::Array(a) => a.len(),
                _ => return Err(format!("`{done}` is not a list")),
            };
            here = match here {
                Value::Array(a) if i < len => &mut a[i],
                _ => return Err(format!("`{done}` has {len} items, so no [{i}]")),
            };
            done = format!("{done}[{i}]");
        }
    }
    Ok(here)
}

/// Sets `value` at `path`, checking it has the kind of the value there: an integer field takes
/// only whole numbers (written as integers), a real field any number, a boolean or string field
/// the same kind, an absent optional field (`None`) any number, boolean or string; a structure or
/// list cannot be set as a whole.
pub fn set(tree: &mut Value, path: &[Segment], value: &Value) -> Result<(), String> {
    let target = slot(tree, path)?;
    let new = match (&*target, value) {
        (Value::Number(old), Value::Number(n)) if old.is_u64() || old.is_i64() => {
            let f = n.as_f64().unwrap_or(f64::NAN);
            if f.fract() != 0.0 || !f.is_finite() {
                return Err(format!("the field takes a whole number, got {n}"));
            }
            if f < 0.0 {
                Value::from(f as i64)
            } else {
                Value::from(f as u64)
            }
        }
        (Value::Number(_), Value::Number(n)) => Value::from(n.as_f64().unwrap_or(f64::NAN)),
        (Value::Bool(_), Value::Bool(_)) | (Value::String(_), Value::String(_)) => value.clone(),
        (Value::Null, Value::Number(_) | Value::Bool(_) | Value::String(_)) => value.clone(),
        (Value::Object(_) | Value::Array(_), _) => {
            return Err(
                "the field is a structure or a list; an axis sets one number, boolean or string"
                    .into(),
            )
        }
        (old, new) => {
            return Err(format!(
                "the field holds {}, the axis gives {}",
                kind(old),
                kind(new)
            ))
        }
    };
    *target = new;
    Ok(())
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "nothing",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "a structure",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn paths_parse_and_reject_garbage() {
        let p = parse_path("robots[0].robot.contact").unwrap();
        assert_eq!(p[0].name, "robots");
        assert_eq!(p[0].index, vec![0]);
        assert_eq!(p[2].name, "contact");
        for bad in ["", "a..b", "a[x]", "a[0", "a-b", "a]0["] {
            assert!(parse_path(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_steps_through_variants_and_checks_kinds() {
        let mut t = json!({"task": {"Racing": {"mpc": {"horizon": 15, "r": 1.5}}},
                           "robots": [{"cg_offset": null}]});
        set(
            &mut t,
            &parse_path("task.mpc.horizon").unwrap(),
            &json!(25.0),
        )
        .unwrap();
        assert_eq!(t["task"]["Racing"]["mpc"]["horizon"], json!(25));
        assert!(set(
            &mut t,
            &parse_path("task.mpc.horizon").unwrap(),
            &json!(2.5)
        )
        .is_err());
        assert!(set(&mut t, &parse_path("task.mpc.r").unwrap(), &json!("x")).is_err());
        assert!(set(&mut t, &parse_path("task.mpc").unwrap(), &json!(1)).is_err());
        assert!(set(&mut t, &parse_path("task.mpc.nope").unwrap(), &json!(1)).is_err());
        assert!(set(
            &mut t,
            &parse_path("robots[1].cg_offset").unwrap(),
            &json!(1)
        )
        .is_err());
        set(
            &mut t,
            &parse_path("robots[0].cg_offset").unwrap(),
            &json!(0.02),
        )
        .unwrap();
        assert_eq!(t["robots"][0]["cg_offset"], json!(0.02));
    }
}
