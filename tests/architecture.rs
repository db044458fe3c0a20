//! The structure docs/ARCHITECTURE.md describes, read from the source and from Cargo: the crates depend on one
//! another in one order and the low ones on no graphics crate (`cargo metadata`); within each crate no two
//! modules import each other around a circle (a parent depends on its children; a child using its parent's
//! items is no circle); the viewer's core never names the platform (no `cfg(target_arch)` in
//! `crates/viewer/src` but the hosts' own folders and their two declarations); and no function returns
//! `Result<_, String>`.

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

/// Each crate's source folder (this package's `src/` and every `crates/*/src`), with its Rust files.
fn crates() -> Vec<(PathBuf, Vec<PathBuf>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("src")];
    let mut members: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates")
        .map(|e| e.expect("entry").path().join("src"))
        .collect();
    members.sort();
    dirs.extend(members);
    dirs.into_iter()
        .map(|src| {
            let mut files = Vec::new();
            rust_files(&src, &mut files);
            files.sort();
            (src, files)
        })
        .collect()
}

#[test]
fn no_two_modules_import_each_other_around_a_circle() {
    let mut all_modules = 0;
    let mut all_edges = 0;
    let mut circles = Vec::new();
    for (src, files) in crates() {
        let (modules, edges, found) = circles_of(&src, &files);
        all_modules += modules;
        all_edges += edges;
        circles.extend(found.into_iter().map(|c| format!("{}: {c}", src.display())));
    }
    assert!(
        all_modules > 60,
        "the source was read: {all_modules} modules"
    );
    assert!(all_edges > 150, "imports were found");
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}

/// The modules of one crate, its import edges, and the circles among them.
fn circles_of(src: &Path, files: &[PathBuf]) -> (usize, usize, Vec<String>) {
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(src, f)).collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let module = module_of(src, file);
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
    let count = edges.values().map(BTreeSet::len).sum();
    (modules.len(), count, circles)
}

#[test]
fn the_viewer_core_never_names_the_platform_and_no_error_is_a_bare_string() {
    let mut named = Vec::new();
    let mut strings = Vec::new();
    for (src, files) in crates() {
        let viewer = src.ends_with("crates/viewer/src");
        for file in &files {
            let text = std::fs::read_to_string(file).expect("read");
            let body = code(&text);
            let rel = file
                .strip_prefix(&src)
                .expect("under src")
                .display()
                .to_string();
            let host = rel.starts_with("native/") || rel.starts_with("web/");
            // The crate root declares the two hosts, each for its platform; nothing else may.
            let declared = body
                .replace("#[cfg(not(target_arch = \"wasm32\"))]\npub mod native;", "")
                .replace("#[cfg(target_arch = \"wasm32\")]\npub mod web;", "");
            if viewer && !host && declared.contains("target_arch") {
                named.push(rel.clone());
            }
            for (n, line) in body.lines().enumerate() {
                let compact: String = line.chars().filter(|c| !c.is_whitespace()).collect();
                if compact.contains(",String>{") && compact.contains("->Result<") {
                    strings.push(format!("{}/{rel}:{}", src.display(), n + 1));
                }
            }
        }
    }
    assert!(
        named.is_empty(),
        "the viewer's core names the platform in {named:?}"
    );
    assert!(strings.is_empty(), "errors as bare strings at {strings:?}");
}

/// This workspace's packages and, for each, the packages its normal (not dev) dependencies reach, with the
/// members' features as `features` (extra arguments of `cargo metadata`) choose.
fn dependency_closures(features: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline"])
        .args(features)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let name_of = |id: &str| -> String {
        meta["packages"]
            .as_array()
            .and_then(|ps| ps.iter().find(|p| p["id"] == id))
            .and_then(|p| p["name"].as_str())
            .unwrap_or(id)
            .to_string()
    };
    let mut direct: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for node in meta["resolve"]["nodes"].as_array().expect("nodes") {
        let deps = node["deps"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|d| {
                d["dep_kinds"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .any(|k| k["kind"].is_null())
            })
            .map(|d| name_of(d["pkg"].as_str().unwrap_or_default()))
            .collect();
        direct.insert(name_of(node["id"].as_str().unwrap_or_default()), deps);
    }
    let members: Vec<String> = meta["workspace_members"]
        .as_array()
        .expect("members")
        .iter()
        .map(|m| name_of(m.as_str().unwrap_or_default()))
        .collect();
    members
        .into_iter()
        .map(|m| {
            let mut seen = BTreeSet::new();
            let mut stack = direct.get(&m).cloned().unwrap_or_default();
            while let Some(p) = stack.pop() {
                if seen.insert(p.clone()) {
                    stack.extend(direct.get(&p).cloned().unwrap_or_default());
                }
            }
            (m, seen)
        })
        .collect()
}

#[test]
fn the_crates_depend_on_one_another_in_one_order_and_the_low_ones_on_no_graphics() {
    let closures = dependency_closures(&[]);
    let order = [
        "mecanum-core",
        "mecanum-scene",
        "mecanum-io",
        "mecanum-render",
        "mecanum-runs",
        "mecanum-viewer",
        "mecanum-mrac",
    ];
    for (k, name) in order.iter().enumerate() {
        let reached = closures
            .get(*name)
            .unwrap_or_else(|| panic!("no package {name}"));
        for higher in &order[k + 1..] {
            assert!(!reached.contains(*higher), "{name} reaches {higher}");
        }
    }
    // What draws (a GPU, a window, a UI) is out of reach of the simulation, the scene and the runs.
    for name in [
        "mecanum-core",
        "mecanum-scene",
        "mecanum-io",
        "mecanum-runs",
    ] {
        for graphics in ["wgpu", "winit", "egui", "egui-wgpu"] {
            assert!(
                !closures[name].contains(graphics),
                "{name} reaches {graphics}"
            );
        }
    }
    assert!(
        closures["mecanum-render"].contains("wgpu"),
        "the graph was read"
    );
    // The Python package simulates and sweeps without a graphics crate: rendering is its `render` feature.
    let simulation_only = dependency_closures(&["--no-default-features"]);
    for graphics in ["wgpu", "winit", "egui"] {
        assert!(
            !simulation_only["mecanum-mrac-python"].contains(graphics),
            "the Python package without `render` reaches {graphics}"
        );
    }
    assert!(
        closures["mecanum-mrac-python"].contains("wgpu"),
        "with it, frames"
    );
}
