//! Names that become file and folder names (the scene's `name`, each robot case's `name`):
//! a safe character set, a length cap, no duplicates among the robots. With these rules a name
//! joined to the output folder stays inside it: it has no path separator, cannot be `.` or
//! `..` (it may not start with a dot), and is not absolute.

use super::scene_file::Locator;
use super::schema::SceneSpec;
use super::SceneError;

/// Longest admitted name, characters.
pub const MAX_NAME_LEN: usize = 64;

/// Why `name` is not a safe file-name component, or `None` if it is one: 1 to
/// [`MAX_NAME_LEN`] characters from `A-Z a-z 0-9 _ - .`, not starting with `.` or `-`.
pub fn name_problem(name: &str) -> Option<String> {
    let n = name.chars().count();
    if n == 0 {
        return Some("must not be empty".into());
    }
    if n > MAX_NAME_LEN {
        return Some(format!(
            "is {n} characters long, more than the limit {MAX_NAME_LEN}"
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')))
    {
        return Some(format!(
            "contains {c:?}: names become file names, so only A-Z, a-z, 0-9, `_`, `-` and `.` \
             are allowed"
        ));
    }
    if name.starts_with('.') || name.starts_with('-') {
        return Some("must not start with `.` or `-`".into());
    }
    None
}

/// `dir` joined with `file`, after checking that the result lies inside `dir`: `file` must be
/// one plain path component (not empty, not absolute, no separator, not `.` or `..`). The
/// name rules above already guarantee this for names from input files; this check holds
/// whatever the name's source.
pub fn join_inside(dir: &std::path::Path, file: &str) -> Result<std::path::PathBuf, String> {
    use std::path::Component;
    let mut parts = std::path::Path::new(file).components();
    match (parts.next(), parts.next()) {
        (Some(Component::Normal(c)), None) if c == std::ffi::OsStr::new(file) => Ok(dir.join(file)),
        _ => Err(format!(
            "`{}` is not a plain file name: joined to {} it would not stay inside that folder",
            crate::robot::clip_message(file),
            dir.display()
        )),
    }
}

/// Checks the scene's name and its robots' names (safe, and no two robots alike).
pub(crate) fn check_names(spec: &SceneSpec, at: &Locator) -> Result<(), SceneError> {
    if let Some(why) = name_problem(&spec.name) {
        return Err(at.err("name", format!("the scene name {why}")));
    }
    for (i, case) in spec.robots.iter().enumerate() {
        if let Some(why) = name_problem(&case.name) {
            return Err(at.item_err("robots", i, "name", format!("the robot name {why}")));
        }
        if let Some(j) = spec.robots[..i].iter().position(|c| c.name == case.name) {
            return Err(at.item_err(
                "robots",
                i,
                "name",
                format!(
                    "robots[{j}] has the same name `{}`: their output files would overwrite \
                     each other",
                    case.name
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::name_problem;

    #[test]
    fn safe_names_pass_and_paths_do_not() {
        for ok in ["p1", "tracking-p1-d1-pi3", "a.b_c", "R2D2"] {
            assert_eq!(name_problem(ok), None, "{ok}");
        }
        for bad in [
            "",
            "/abs/path/R",
            "../../X",
            "..",
            ".hidden",
            "a/b",
            "a\\b",
            "nul\0",
            "é",
            "-x",
        ] {
            assert!(name_problem(bad).is_some(), "{bad:?}");
        }
        assert!(name_problem(&"x".repeat(65)).is_some());
        assert!(name_problem(&"x".repeat(64)).is_none());
    }

    #[test]
    fn clip_message_shortens_digit_runs_and_long_words() {
        use crate::robot::clip_message;
        let n = format!("1{}", "0".repeat(300));
        assert_eq!(
            clip_message(&format!("got {n} here")),
            "got 100000...(301 digits) here"
        );
        assert_eq!(clip_message("got 123456789012 ok"), "got 123456789012 ok");
        let w = "x".repeat(100);
        assert_eq!(clip_message(&w), format!("{}...", "x".repeat(40)));
    }
}
