//! The layers of the library, read from its source: the module tree is the file tree, no module
//! imports from a layer above its own, and the modules within a layer import one another without
//! a cycle (proofs/layers.md).
//!
//! The layers, from the bottom: `control` (the paper's law and sequencer with their rules and
//! limits, no_std), `ext` (what extends it for a robot), `tools` (what sits on top, with std).
//! The crate root and `proofs` belong to no layer: they only declare and re-export.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom first.
const LAYERS: [&str; 3] = ["control", "ext", "tools"];

/// A source file of the library: its module path (`["control", "law"]`), its text with the
/// comments removed, and where it is.
struct Source {
    module: Vec<String>,
    code: String,
    file: PathBuf,
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, sorted.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .expect("src/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file under src/: `lib.rs` is the root, `a/mod.rs` and `a.rs` are `a`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src()).expect("a file under src/");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("a file name");
    let stem = last.strip_suffix(".rs").expect("a .rs file");
    if stem != "mod" && !(parts.is_empty() && stem == "lib") {
        parts.push(stem.to_string());
    }
    parts
}

/// The text without its comments (line comments, doc comments and block comments) and without
/// the contents of string literals, so that a path named in prose or in a message is not read
/// as an import.
fn strip(text: &str) -> String {
    let bytes: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let next = bytes.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < bytes.len() && bytes[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < bytes.len() {
                if bytes[i] == '/' && bytes.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if bytes[i] == '*' && bytes.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == '"' {
            out.push('"');
            i += 1;
            while i < bytes.len() && bytes[i] != '"' {
                if bytes[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            out.push('"');
            i += 1;
        } else if c == '\'' && next.is_some_and(|n| n != '\\') && bytes.get(i + 2) == Some(&'\'') {
            // A char literal such as '"' (lifetimes have no closing quote).
            out.push_str("' '");
            i += 3;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn sources() -> Vec<Source> {
    let mut paths = Vec::new();
    files(&src(), &mut paths);
    paths
        .into_iter()
        .map(|file| Source {
            module: module_of(&file),
            code: strip(&fs::read_to_string(&file).expect("a readable source file")),
            file,
        })
        .collect()
}

/// The identifiers that follow `prefix` in `code` (`crate::` → `law`, `control`, …), each with
/// the rest of its path (`crate::control::law::Gains` → ["control", "law", "Gains"]). A `use`
/// group `crate::{a, b::c}` gives each member.
fn paths_after(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        out.extend(path_tree(rest));
    }
    out
}

/// The paths of one `use` tree at the start of `s`: `a::b::C` or `a::{b, c::D}`.
fn path_tree(s: &str) -> Vec<Vec<String>> {
    let s = s.trim_start();
    if let Some(inner) = s.strip_prefix('{') {
        let mut depth = 1;
        let mut end = 0;
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = i;
                        break;
                    }
                }
                _ => {}
            }
        }
        let mut out = Vec::new();
        let mut depth = 0;
        let mut start = 0;
        let body = &inner[..end];
        for (i, c) in body.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    out.extend(path_tree(&body[start..i]));
                    start = i + 1;
                }
                _ => {}
            }
        }
        out.extend(path_tree(&body[start..]));
        return out.into_iter().filter(|p| !p.is_empty()).collect();
    }
    let ident: String = s
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    if ident.is_empty() {
        return vec![Vec::new()];
    }
    let after = &s[ident.len()..];
    if let Some(tail) = after.strip_prefix("::") {
        path_tree(tail)
            .into_iter()
            .map(|mut p| {
                p.insert(0, ident.clone());
                p
            })
            .collect()
    } else {
        vec![vec![ident]]
    }
}

/// Where the crate root's names lead: each name the root declares (`pub mod control`) or
/// re-exports (`pub use control::{law, pose}`, `pub use law::Gains`) mapped to the module path
/// it stands for, read from src/lib.rs.
fn root_names(lib: &str) -> BTreeMap<String, Vec<String>> {
    let mut names: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for layer in LAYERS {
        names.insert(layer.to_string(), vec![layer.to_string()]);
    }
    names.insert("proofs".into(), vec!["proofs".into()]);
    // Re-exports may build on one another (`pub use control::law;` then `pub use law::Gains;`):
    // resolve until nothing changes.
    let uses: Vec<Vec<String>> = paths_after(lib, "pub use ");
    loop {
        let before = names.len();
        for path in &uses {
            let Some(first) = path.first() else { continue };
            let Some(base) = names.get(first).cloned() else {
                continue;
            };
            let mut full = base;
            full.extend(path[1..].iter().cloned());
            let name = path.last().expect("a non-empty path").clone();
            names.entry(name).or_insert(full);
        }
        if names.len() == before {
            break;
        }
    }
    names
}

/// The module a path imported from the crate root names: its layer and the module one below the
/// layer (`["control", "law", "Gains"]` → ("control", "law")). `None` for the root and proofs.
fn unit(full: &[String]) -> Option<(usize, String)> {
    let layer = LAYERS
        .iter()
        .position(|l| full.first() == Some(&l.to_string()))?;
    Some((layer, full.get(1).cloned().unwrap_or_default()))
}

/// An import: the layer, the module below the layer, and the path as written.
type Import = (usize, String, String);

/// A module one level below a layer: (layer, module).
type Unit = (usize, String);

/// The imports of each file, resolved to (layer, module below the layer).
fn imports(sources: &[Source]) -> Vec<(&Source, Vec<Import>)> {
    let lib = sources
        .iter()
        .find(|s| s.module.is_empty())
        .expect("src/lib.rs");
    let names = root_names(&lib.code);
    sources
        .iter()
        .map(|s| {
            let mut found = Vec::new();
            for path in paths_after(&s.code, "crate::") {
                let Some(first) = path.first() else { continue };
                let Some(base) = names.get(first) else {
                    panic!(
                        "{}: `crate::{}` names nothing the crate root declares or re-exports",
                        s.file.display(),
                        path.join("::")
                    );
                };
                let mut full = base.clone();
                full.extend(path[1..].iter().cloned());
                if let Some((layer, module)) = unit(&full) {
                    found.push((layer, module, format!("crate::{}", path.join("::"))));
                }
            }
            (s, found)
        })
        .collect()
}

/// Checks proofs/layers.md §1: the module tree is the file tree: no `#[path]` attribute, each file declared by a
/// `mod` in the file of its parent module, and each `mod name;` backed by a file.
#[test]
fn the_module_tree_is_the_file_tree() {
    let sources = sources();
    let mut problems = Vec::new();
    let modules: BTreeSet<Vec<String>> = sources.iter().map(|s| s.module.clone()).collect();
    for s in &sources {
        if s.code.contains("#[path") {
            problems.push(format!("{}: a #[path] attribute", s.file.display()));
        }
        // Declared modules: `mod name;` (with any visibility and attributes before it).
        for line in s.code.lines() {
            let line = line.trim();
            let decl = line
                .strip_prefix("pub ")
                .or_else(|| line.strip_prefix("pub(crate) "))
                .unwrap_or(line);
            if let Some(name) = decl.strip_prefix("mod ").and_then(|d| d.strip_suffix(';')) {
                let mut child = s.module.clone();
                child.push(name.trim().to_string());
                if !modules.contains(&child) {
                    problems.push(format!("{}: `mod {name};` has no file", s.file.display()));
                }
            }
        }
    }
    for s in &sources {
        let Some((name, parent)) = s.module.split_last() else {
            continue;
        };
        let parent = sources
            .iter()
            .find(|p| p.module == parent)
            .unwrap_or_else(|| panic!("{}: no file for its parent module", s.file.display()));
        let declared = parent.code.lines().any(|l| {
            let l = l.trim();
            l.ends_with(&format!("mod {name};"))
        });
        if !declared {
            problems.push(format!(
                "{}: not declared by `mod {name};` in {}",
                s.file.display(),
                parent.file.display()
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Checks proofs/layers.md §2: no module imports from a layer above its own: `control` imports only from `control`,
/// `ext` from `control` and `ext`; `tools` from any of them.
#[test]
fn no_module_imports_from_a_layer_above_its_own() {
    let sources = sources();
    let mut problems = Vec::new();
    let mut checked = 0;
    for (s, found) in imports(&sources) {
        let Some((own, _)) = unit(&s.module) else {
            continue;
        };
        for (layer, _, path) in found {
            checked += 1;
            if layer > own {
                problems.push(format!(
                    "{} ({}) imports `{path}` ({})",
                    s.file.display(),
                    LAYERS[own],
                    LAYERS[layer]
                ));
            }
        }
    }
    // The check read the imports: the layers import from one another hundreds of times.
    assert!(checked > 100, "only {checked} imports found");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Checks proofs/layers.md §3: the modules below each layer (`control::law`, `control::sequencer`, `tools::sim`, …)
/// import one another without a cycle.
#[test]
fn the_modules_of_a_layer_import_one_another_without_a_cycle() {
    let sources = sources();
    let mut edges: BTreeMap<Unit, BTreeMap<Unit, String>> = BTreeMap::new();
    for (s, found) in imports(&sources) {
        let Some(own) = unit(&s.module) else { continue };
        for (layer, module, path) in found {
            let to = (layer, module);
            if to != own && !to.1.is_empty() {
                edges
                    .entry(own.clone())
                    .or_default()
                    .entry(to)
                    .or_insert_with(|| format!("{} imports `{path}`", s.file.display()));
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        node: &Unit,
        edges: &BTreeMap<Unit, BTreeMap<Unit, String>>,
        stack: &mut Vec<Unit>,
        done: &mut BTreeSet<Unit>,
    ) -> Option<String> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            let cycle: Vec<String> = stack[at..]
                .iter()
                .chain(std::iter::once(node))
                .map(|(l, m)| format!("{}::{m}", LAYERS[*l]))
                .collect();
            let why: Vec<String> = stack[at..]
                .iter()
                .zip(stack[at + 1..].iter().chain(std::iter::once(node)))
                .map(|(a, b)| edges[a][b].clone())
                .collect();
            return Some(format!("{}\n  {}", cycle.join(" → "), why.join("\n  ")));
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node.clone());
        for next in edges.get(node).into_iter().flat_map(|e| e.keys()) {
            if let Some(found) = visit(next, edges, stack, done) {
                return Some(found);
            }
        }
        stack.pop();
        done.insert(node.clone());
        None
    }
    let mut done = BTreeSet::new();
    for node in edges.keys() {
        if let Some(cycle) = visit(node, &edges, &mut Vec::new(), &mut done) {
            panic!("a module cycle: {cycle}");
        }
    }
}

/// Checks proofs/layers.md §4: the checker reads a group import, skips prose and strings, and resolves a name the
/// root re-exports to its layer.
#[test]
fn the_checker_reads_imports_and_skips_prose() {
    let code = strip(
        "use crate::{law::Gains, sim::{run, Settings}};\n/// [`crate::scenario::X`]\nlet s = \"crate::plot\"; // crate::robustness\n",
    );
    let paths = paths_after(&code, "crate::");
    assert_eq!(
        paths,
        vec![
            vec!["law".to_string(), "Gains".into()],
            vec!["sim".into(), "run".into()],
            vec!["sim".into(), "Settings".into()],
        ]
    );
    let names =
        root_names("pub use control::{law, pose};\npub use law::Gains;\npub use tools::sim;");
    assert_eq!(unit(&names["Gains"]), Some((0, "law".into())));
    assert_eq!(unit(&names["sim"]), Some((2, "sim".into())));
}
