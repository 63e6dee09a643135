//! The library's module graph has no circles: each module's `crate::…` and `super::…` paths,
//! resolved to the module files they name (through the `pub use` re-exports of a folder's
//! `mod.rs`), form a graph without cycles. A circle would mean that no module of it can be
//! understood, tested or moved without the others (the renderer reaching the benchmark, the
//! scene knowing its presets).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path ("render/sky", "lib" for the root) → source, for every file under `src/`.
fn modules(dir: &Path, prefix: &str, out: &mut BTreeMap<String, String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            modules(&path, &format!("{prefix}{stem}/"), out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let name = match stem.as_str() {
                "mod" => prefix.trim_end_matches('/').to_string(),
                _ => format!("{prefix}{stem}"),
            };
            out.insert(name, std::fs::read_to_string(&path).unwrap());
        }
    }
}

/// The code of a file without comments and without its unit tests.
fn code(source: &str) -> String {
    let body = source.split("#[cfg(test)]\nmod tests").next().unwrap();
    body.lines()
        .map(|l| l.split("//").next().unwrap())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path `prefix::a::b` or `prefix::{a, b::c}` in `code`, as segment lists.
fn paths(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().last();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let head: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let base: Vec<String> = head
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let after = &rest[head.len()..];
        if head.ends_with("::") && after.starts_with('{') {
            let group = &after[1..after.find('}').unwrap_or(after.len())];
            for item in group.split(',') {
                let mut p = base.clone();
                p.extend(
                    item.split_whitespace()
                        .next()
                        .unwrap_or("")
                        .split("::")
                        .filter(|s| !s.is_empty())
                        .map(String::from),
                );
                out.push(p);
            }
        } else {
            out.push(base);
        }
    }
    out
}

/// Module → the modules its code names, for every module of the library.
fn dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let mut files = BTreeMap::new();
    modules(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        "",
        &mut files,
    );
    let module = |path: &[String]| path.join("/");
    // `pub use child::{A, B}` in a folder's mod.rs (or lib.rs): (folder, A) → folder/child.
    let mut reexports = BTreeMap::new();
    for (name, source) in &files {
        let folder = if name == "lib" {
            String::new()
        } else {
            name.clone()
        };
        for line in code(source).lines() {
            let Some(rest) = line.trim().strip_prefix("pub use ") else {
                continue;
            };
            for p in paths(&format!(" crate::{rest}"), "crate::") {
                if let [child, .., item] = p.as_slice() {
                    let target = if folder.is_empty() {
                        child.clone()
                    } else {
                        format!("{folder}/{child}")
                    };
                    reexports.insert((folder.clone(), item.clone()), target);
                }
            }
        }
    }
    // A path names the longest module file it reaches, or the module a folder re-exports from.
    let resolve = |segments: &[String]| -> Option<String> {
        let mut at: Vec<String> = Vec::new();
        for s in segments {
            let mut next = at.clone();
            next.push(s.clone());
            if files.contains_key(&module(&next)) {
                at = next;
            } else {
                return reexports
                    .get(&(module(&at), s.clone()))
                    .cloned()
                    .or_else(|| (!at.is_empty()).then(|| module(&at)));
            }
        }
        (!at.is_empty()).then(|| module(&at))
    };
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (name, source) in &files {
        let code = code(source);
        let parent: Vec<String> = name
            .split('/')
            .map(String::from)
            .collect::<Vec<_>>()
            .split_last()
            .map(|(_, p)| p.to_vec())
            .unwrap_or_default();
        let mut targets: Vec<String> = paths(&code, "crate::")
            .iter()
            .filter_map(|p| resolve(p))
            .collect();
        for p in paths(&code, "super::") {
            let mut full = parent.clone();
            full.extend(p);
            targets.extend(resolve(&full));
        }
        // A folder's own mod.rs declares its children: that is containment, not use.
        let folder = module(&parent);
        edges.entry(name.clone()).or_default().extend(
            targets
                .into_iter()
                .filter(|t| t != name && *t != folder && !t.is_empty()),
        );
    }
    assert!(files.len() > 40, "only {} modules read", files.len());
    assert!(
        edges.values().map(BTreeSet::len).sum::<usize>() > 100,
        "too few dependencies found: the path reader is broken"
    );
    edges
}

/// A circle of `edges`, if there is one (depth-first search for a back edge).
fn circle(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        v: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        stack.push(v.to_string());
        for w in edges.get(v).into_iter().flatten() {
            match state.get(w.as_str()) {
                Some(1) => {
                    let start = stack.iter().position(|s| s == w).unwrap();
                    let mut circle = stack[start..].to_vec();
                    circle.push(w.clone());
                    return Some(circle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(w, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in edges.keys() {
        if !state.contains_key(v.as_str()) {
            if let Some(circle) = visit(v, edges, &mut state, &mut Vec::new()) {
                return Some(circle);
            }
        }
    }
    None
}

#[test]
fn the_library_modules_form_no_circle() {
    if let Some(c) = circle(&dependencies()) {
        panic!("a dependency circle: {}", c.join(" → "));
    }
}

/// The folders (and the top-level files) form no circle either: a folder is a layer that can
/// be read knowing only the layers below it (`model` below `lut`, `passes` below `render`).
#[test]
fn the_library_folders_form_no_circle() {
    let top = |m: &str| m.split('/').next().unwrap().to_string();
    let mut folders: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (from, to) in dependencies() {
        // The crate root declares and re-exports every folder: containment, not use.
        if from == "lib" {
            continue;
        }
        let entry = folders.entry(top(&from)).or_default();
        entry.extend(to.iter().map(|t| top(t)).filter(|t| *t != top(&from)));
    }
    if let Some(c) = circle(&folders) {
        panic!("a circle between folders: {}", c.join(" → "));
    }
    assert!(folders.len() > 10, "only {} folders", folders.len());
}

/// Every pass is one module named as its shader (`shaders/X.wgsl` ↔ `src/passes/X.rs`), which
/// names its shader and links its CPU mirror.
#[test]
fn every_pass_shader_has_its_module_and_mirror() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for folder in ["hoffman", "physical", "clouds", "frame", "probe"] {
        let list = |dir: std::path::PathBuf, ext: &str| -> BTreeSet<String> {
            std::fs::read_dir(&dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == ext))
                .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
                .filter(|s| s != "mod")
                .collect()
        };
        let shaders = list(root.join("shaders").join(folder), "wgsl");
        let modules = list(root.join("src/passes").join(folder), "rs");
        assert_eq!(
            shaders, modules,
            "shaders/{folder}/ against src/passes/{folder}/"
        );
        for name in &modules {
            let path = root.join(format!("src/passes/{folder}/{name}.rs"));
            let source = std::fs::read_to_string(&path).unwrap();
            let shader = format!("shaders/{folder}/{name}.wgsl");
            let head: String = source
                .lines()
                .take_while(|l| l.starts_with("//!"))
                .collect();
            assert!(
                head.contains(&shader),
                "{}: its doc names {shader}",
                path.display()
            );
            assert!(
                head.contains("CPU mirror: [`"),
                "{}: its doc links its mirror",
                path.display()
            );
            checked += 1;
        }
    }
    assert!(checked >= 19, "only {checked} passes");
}
