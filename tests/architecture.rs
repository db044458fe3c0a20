//! The module structure docs/ARCHITECTURE.md describes, read from the source: no import circle between any
//! two modules of `src/` (a parent depends on its children; a child using its parent's items is no circle), the viewer's core never names
//! the platform (no `cfg(target_arch)` under `src/viewer/`), and no function returns `Result<_, String>`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src") {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `src/a/b.rs` and `src/a/b/mod.rs` → `a::b`; `src/lib.rs` and `src/main.rs` → ``.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file
        .strip_prefix(src)
        .expect("under src")
        .with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts.join("::")
}

/// The text before the unit tests, without line comments.
fn code(text: &str) -> String {
    let body = text.split("#[cfg(test)]\nmod tests").next().unwrap_or(text);
    body.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module a path (`crate::a::b::Item`, `super::x`) names: its longest prefix that is a module.
fn resolve(modules: &BTreeSet<String>, current: &str, path: &[&str]) -> Option<String> {
    let (mut base, rest): (Vec<&str>, &[&str]) = match path.first().copied() {
        Some("crate" | "mecanum_mrac") => (Vec::new(), &path[1..]),
        Some("super") => {
            let mut base: Vec<&str> = current.split("::").filter(|s| !s.is_empty()).collect();
            let mut rest = path;
            while rest.first() == Some(&"super") {
                base.pop();
                rest = &rest[1..];
            }
            (base, rest)
        }
        Some("self") => (
            current.split("::").filter(|s| !s.is_empty()).collect(),
            &path[1..],
        ),
        _ => return None,
    };
    let mut best = None;
    for i in 0..=rest.len() {
        let candidate: Vec<&str> = base
            .iter()
            .copied()
            .chain(rest[..i].iter().copied())
            .collect();
        let name = candidate.join("::");
        if modules.contains(&name) {
            best = Some(name);
        }
    }
    base.clear();
    best
}

/// Every `crate::…`, `super::…` and `self::…` path in `text`, with `use a::{b, c::d}` groups expanded.
fn paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let rest: String = bytes[i..bytes.len().min(i + 14)].iter().collect();
        let starts = ["crate::", "super::", "self::", "mecanum_mrac::"]
            .iter()
            .any(|p| rest.starts_with(p));
        let boundary = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        if starts && boundary {
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_alphanumeric() || bytes[j] == '_' || bytes[j] == ':')
            {
                j += 1;
            }
            let prefix: String = bytes[i..j].iter().collect();
            let prefix = prefix.trim_end_matches(':').to_string();
            if j < bytes.len() && bytes[j] == '{' {
                // A group: each item joined to the prefix.
                let end = bytes[j..]
                    .iter()
                    .position(|c| *c == ';')
                    .map_or(bytes.len(), |p| j + p);
                let group: String = bytes[j + 1..end].iter().collect();
                for item in group.split(',') {
                    let item = item.trim().split(" as ").next().unwrap_or("").trim();
                    let item = item
                        .split("::{")
                        .next()
                        .unwrap_or("")
                        .trim_matches(['{', '}', ' ']);
                    if !item.is_empty() {
                        out.push(
                            format!("{prefix}::{item}")
                                .split("::")
                                .map(String::from)
                                .collect(),
                        );
                    }
                }
                i = end;
                continue;
            }
            out.push(prefix.split("::").map(String::from).collect());
            i = j;
            continue;
        }
        i += 1;
    }
    out
}

fn sources() -> (PathBuf, Vec<PathBuf>) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    (src, files)
}

#[test]
fn no_two_modules_import_each_other_around_a_circle() {
    let (src, files) = sources();
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(&src, f)).collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in &files {
        let module = module_of(&src, file);
        let text = code(&std::fs::read_to_string(file).expect("read"));
        let targets = edges.entry(module.clone()).or_default();
        for path in paths(&text) {
            let parts: Vec<&str> = path.iter().map(String::as_str).collect();
            if let Some(target) = resolve(&modules, &module, &parts) {
                // A module reaching its own ancestor (a child using its parent's items) is no circle.
                let ancestor = target.is_empty()
                    || target == module
                    || module.starts_with(&format!("{target}::"));
                if !ancestor {
                    targets.insert(target);
                }
            }
        }
    }
    // A parent depends on its children (it declares them and re-exports their items), so that reaching a
    // module through its parent's re-exports counts as reaching the children.
    for module in &modules {
        if let Some((parent, _)) = module.rsplit_once("::") {
            edges
                .entry(parent.to_string())
                .or_default()
                .insert(module.clone());
        } else if !module.is_empty() {
            edges
                .entry(String::new())
                .or_default()
                .insert(module.clone());
        }
    }
    // A circle is a path from a module back to itself.
    let mut circles = Vec::new();
    for start in edges.keys() {
        let mut stack = vec![(start.clone(), vec![start.clone()])];
        let mut seen = BTreeSet::new();
        while let Some((at, trail)) = stack.pop() {
            for next in edges.get(&at).into_iter().flatten() {
                if next == start {
                    circles.push(trail.join(" → ") + " → " + start);
                } else if seen.insert(next.clone()) {
                    let mut longer = trail.clone();
                    longer.push(next.clone());
                    stack.push((next.clone(), longer));
                }
            }
        }
    }
    assert!(
        modules.len() > 60,
        "the source was read: {} modules",
        modules.len()
    );
    assert!(
        edges.values().map(BTreeSet::len).sum::<usize>() > 150,
        "imports were found"
    );
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_viewer_core_never_names_the_platform_and_no_error_is_a_bare_string() {
    let (src, files) = sources();
    let mut named = Vec::new();
    let mut strings = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).expect("read");
        let body = code(&text);
        let rel = file
            .strip_prefix(&src)
            .expect("under src")
            .display()
            .to_string();
        if rel.starts_with("viewer/") && body.contains("target_arch") {
            named.push(rel.clone());
        }
        for (n, line) in body.lines().enumerate() {
            let compact: String = line.chars().filter(|c| !c.is_whitespace()).collect();
            if compact.contains(",String>{") && compact.contains("->Result<") {
                strings.push(format!("{rel}:{}", n + 1));
            }
        }
    }
    assert!(
        named.is_empty(),
        "the viewer's core names the platform in {named:?}"
    );
    assert!(strings.is_empty(), "errors as bare strings at {strings:?}");
}
