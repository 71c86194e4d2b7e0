//! Proofs and tests point at each other (proofs/README.md §index).
//!
//! - Every `tests/<file>.rs::<name>` cited in `proofs/*.md` is a test function in that file.
//! - Every test function in `tests/*.rs`, `cli/tests/*.rs` and `ffi/tests/*.rs` has a doc comment that starts
//!   `/// Checks proofs/<file>.md §<n>`, naming a proof file that exists and a section that file
//!   has, and is cited by that proof file; so has every `def test_` of `python/tests/*.py`, in
//!   the first line of its docstring (`"""Checks proofs/<file>.md §<n>`), cited as
//!   `python/tests/<file>.py::<name>`.
//! - Every numbered equation of the paper and Theorem 1 has one row in `proofs/README.md` §eqs,
//!   whose proof sections exist and whose tests are listed by those sections.
//! - Every numbered Statement item and every "Not claimed" entry of a proof has a table row, and
//!   every row names what checks it.
//! - Every row of the README's "What is verified" table links a proof whose table cites the test
//!   files the row lists; each of its claims names the sections that state it, and carries ◇
//!   where they are measured only (or have exceptions).
//! - Every Statement item is proved, ◇ measured (marked in the item and its row, with figures), or
//!   withdrawn into "Not claimed".
//! - Every proof reference in the sources (`<file>.md §<n>`) names a file and a section it has.
//! - Every browser test of `cli/view/test/*.test.mjs` cited in `proofs/*.md` (as
//!   `` `cli/view/test/<file> › <name>` ``) exists, and every one is cited.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A test function found in a test source file.
#[derive(Debug)]
struct TestFn {
    file: String,
    name: String,
    /// The first line of its doc comment, without `///`.
    doc: Option<String>,
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = fs::read_dir(Path::new(ROOT).join(dir))
        .unwrap_or_else(|e| panic!("cannot list {dir}: {e}"))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    out.sort();
    out
}

/// The test functions of one source file: an `fn` whose attribute lines include `#[test]`.
fn test_fns(path: &Path) -> Vec<TestFn> {
    let text = read(path);
    let lines: Vec<&str> = text.lines().map(str::trim).collect();
    let file = path
        .file_name()
        .expect("file name")
        .to_string_lossy()
        .into_owned();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(rest) = line.strip_prefix("fn ") else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let mut j = i;
        let mut is_test = false;
        while j > 0 && lines[j - 1].starts_with("#[") {
            j -= 1;
            is_test |= lines[j].starts_with("#[test]");
        }
        if !is_test {
            continue;
        }
        let mut k = j;
        while k > 0 && lines[k - 1].starts_with("///") {
            k -= 1;
        }
        let doc = (k < j).then(|| lines[k].trim_start_matches('/').trim().to_owned());
        out.push(TestFn {
            file: file.clone(),
            name,
            doc,
        });
    }
    out
}

/// Every `tests/<file>.rs::<name>` cited in `text`, as (file, name).
fn test_citations(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("tests/") {
        rest = &rest[at + "tests/".len()..];
        let cite: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || "_.:/".contains(*c))
            .collect();
        if let Some((file, name)) = cite.split_once("::") {
            out.push((file.to_owned(), name.to_owned()));
        }
    }
    out
}

/// Every proof file as (file name, text), in file-name order.
fn proof_texts() -> Vec<(String, String)> {
    files("proofs", "md")
        .iter()
        .map(|p| {
            let name = p.file_name().expect("file name").to_string_lossy();
            (name.into_owned(), read(p))
        })
        .collect()
}

/// Every `tests/<file>.rs::<name>` cited in a proof, with the proof that cites it.
fn citations() -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    for (proof_name, text) in proof_texts() {
        for (file, name) in test_citations(&text) {
            out.push((proof_name.clone(), file, name));
        }
    }
    out
}

/// The test directories: the library's, the command-line tool's (its tests need its binary), and
/// the C ABI's (its tests build and run the C and C++ programs).
const TEST_DIRS: [&str; 3] = ["tests", "cli/tests", "ffi/tests"];

/// The Python package's tests (pytest, run by `.ci/python`), cited as
/// `python/tests/<file>.py::<name>`.
const PYTHON_TEST_DIR: &str = "python/tests";

/// The test functions of one Python test file: a top-level `def test_<name>(`, whose doc is the
/// first line of the docstring on the line after it (`"""Checks proofs/…`), without the quotes.
fn python_test_fns(path: &Path) -> Vec<TestFn> {
    let text = read(path);
    let lines: Vec<&str> = text.lines().collect();
    let file = path
        .file_name()
        .expect("file name")
        .to_string_lossy()
        .into_owned();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(rest) = line.strip_prefix("def test_") else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let doc = lines
            .get(i + 1)
            .and_then(|l| l.trim().strip_prefix("\"\"\""))
            .map(|d| d.trim_end_matches("\"\"\"").trim().to_owned());
        out.push(TestFn {
            file: file.clone(),
            name: format!("test_{name}"),
            doc,
        });
    }
    out
}

fn all_tests() -> BTreeMap<(String, String), TestFn> {
    let rust = TEST_DIRS
        .iter()
        .flat_map(|dir| files(dir, "rs"))
        .collect::<Vec<_>>();
    let python = files(PYTHON_TEST_DIR, "py");
    let python_tests: Vec<TestFn> = python.iter().flat_map(|p| python_test_fns(p)).collect();
    // A reader that finds no Python test would pass every check of them vacuously.
    assert!(
        !python_tests.is_empty(),
        "no `def test_` found in {PYTHON_TEST_DIR}"
    );
    rust.iter()
        .flat_map(|p| test_fns(p))
        .chain(python_tests)
        .map(|t| ((t.file.clone(), t.name.clone()), t))
        .collect()
}

/// Checks proofs/README.md §index: every test a proof cites exists.
#[test]
fn proofs_cite_only_existing_tests() {
    let tests = all_tests();
    let missing: Vec<String> = citations()
        .into_iter()
        .filter(|(_, file, name)| !tests.contains_key(&(file.clone(), name.clone())))
        .map(|(proof, file, name)| format!("{proof} cites tests/{file}::{name}"))
        .collect();
    assert!(
        missing.is_empty(),
        "cited tests that do not exist:\n{}",
        missing.join("\n")
    );
}

/// Checks proofs/README.md §index: every test names an existing proof and section, and that
/// proof cites it back.
#[test]
fn every_test_names_its_proof() {
    let cited: Vec<(String, String, String)> = citations();
    let mut problems = Vec::new();
    for t in all_tests().values() {
        let Some(doc) = &t.doc else {
            problems.push(format!("tests/{}::{} has no doc comment", t.file, t.name));
            continue;
        };
        let Some(rest) = doc.strip_prefix("Checks proofs/") else {
            problems.push(format!(
                "tests/{}::{}: doc does not start `Checks proofs/`",
                t.file, t.name
            ));
            continue;
        };
        let Some((proof, after)) = rest.split_once(' ') else {
            problems.push(format!(
                "tests/{}::{}: no section after the proof file",
                t.file, t.name
            ));
            continue;
        };
        let section: String = after
            .trim_start()
            .chars()
            .take_while(|c| !c.is_whitespace() && *c != ':' && *c != ',')
            .collect();
        let path = Path::new(ROOT).join("proofs").join(proof);
        if !path.exists() {
            problems.push(format!(
                "tests/{}::{} names {proof}, which does not exist",
                t.file, t.name
            ));
            continue;
        }
        if !section.starts_with('§') || !read(&path).contains(section.as_str()) {
            problems.push(format!(
                "tests/{}::{} names {proof} {section}, not found there",
                t.file, t.name
            ));
        }
        let cites_back = cited
            .iter()
            .any(|(p, f, n)| p == proof && *f == t.file && *n == t.name);
        if !cites_back {
            problems.push(format!(
                "tests/{}::{} is not cited by {proof}",
                t.file, t.name
            ));
            continue;
        }
        // The section the test names is the one whose table row cites it.
        let text = read(&path);
        let me = format!("{}::{}", t.file, t.name);
        // A withdrawn claim's test names its entry: `§7 (Not claimed N2)`.
        let entry = doc.split_once("(Not claimed ").map(|(_, n)| {
            n.chars()
                .take_while(char::is_ascii_alphanumeric)
                .collect::<String>()
        });
        let mut rows = rows_of_step(&text, &section);
        if let Some(entry) = &entry {
            rows.extend(rows_of_step(&text, entry));
        }
        if !rows.is_empty() && !rows.iter().any(|r| r.contains(&me)) {
            problems.push(format!(
                "tests/{}::{} names {proof} {section}, whose table rows do not cite it",
                t.file, t.name
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "traceability problems:\n{}",
        problems.join("\n")
    );
}

/// The table rows of `text` whose Step cell lists `step` among its steps (`| §1, §2 ◇ |`).
fn rows_of_step<'a>(text: &'a str, step: &str) -> Vec<&'a str> {
    text.lines()
        .filter(|l| {
            l.strip_prefix("| ").is_some_and(|r| {
                let cell = r.split('|').next().unwrap_or("");
                cell.split([',', ' ']).any(|s| s.trim() == step)
            })
        })
        .collect()
}

/// Checks proofs/README.md §index: every proof file is in the API docs: `src/proofs.rs` includes
/// each `proofs/*.md` with `include_str!`, and includes nothing else.
#[test]
fn every_proof_is_in_the_api_docs() {
    let module = read(&Path::new(ROOT).join("src/proofs.rs"));
    let included: Vec<String> = module
        .split("include_str!(\"../proofs/")
        .skip(1)
        .filter_map(|s| s.split_once('"').map(|(f, _)| f.to_owned()))
        .collect();
    let proofs: Vec<String> = files("proofs", "md")
        .iter()
        .map(|p| {
            p.file_name()
                .expect("file name")
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert_eq!(included, proofs, "src/proofs.rs against proofs/");
}

/// Checks proofs/README.md §index: the item links that `src/proofs.rs` appends to a proof's module
/// in the API docs name only items that the proof's own table names (a stale link fails here; a
/// broken one fails the docs build, which CI runs with `-D warnings`).
#[test]
fn proof_item_links_name_items_of_their_tables() {
    let module = read(&Path::new(ROOT).join("src/proofs.rs"));
    for block in module.split("#[doc = include_str!(\"../proofs/").skip(1) {
        let Some((file, rest)) = block.split_once('"') else {
            continue;
        };
        let Some((_, links)) = rest.split_once("## The items of this proof") else {
            continue;
        };
        let links = links.split("pub mod").next().unwrap_or("");
        let text = read(&Path::new(ROOT).join("proofs").join(file));
        let table: String = text
            .lines()
            .filter(|l| l.starts_with("| §"))
            .collect::<Vec<_>>()
            .join("\n");
        for name in links.split("- [`").skip(1) {
            let name = name.split('`').next().unwrap_or("");
            assert!(
                table.contains(&format!("`{name}`")),
                "src/proofs.rs links {name} for proofs/{file}, whose table does not name it"
            );
        }
    }
}

/// The number of the paper's last numbered equation: it numbers eqs. (1)–(27).
const LAST_EQUATION: u32 = 27;

/// The lines of the section of `text` that starts with the heading `heading`, up to the next
/// `## ` heading.
fn section<'a>(text: &'a str, heading: &str) -> Vec<&'a str> {
    text.lines()
        .skip_while(|l| !l.starts_with(heading))
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .collect()
}

/// The cells of a table row `| a | b | … |`, trimmed (`\|` inside a cell is not a separator).
fn cells(row: &str) -> Vec<String> {
    let inner = row.trim().trim_start_matches('|').trim_end_matches('|');
    inner
        .replace("\\|", "\u{0}")
        .split('|')
        .map(|c| c.trim().replace('\u{0}', "\\|"))
        .collect()
}

/// The rows of the table of `text` whose Step cell is `step` (`| §2 |`, `| §5 ◇ |`).
fn step_rows<'a>(text: &'a str, step: &str) -> Vec<&'a str> {
    text.lines()
        .filter(|l| {
            l.strip_prefix("| ")
                .is_some_and(|r| r.split_whitespace().next() == Some(step))
        })
        .collect()
}

/// Whether a proof file with the text `text` has the step `step`: a row of its table or a
/// heading (`### §7 Deviation`, `## §E1 Eq. (12)`).
fn has_step(text: &str, step: &str) -> bool {
    !step_rows(text, step).is_empty()
        || text.lines().any(|l| {
            l.starts_with('#') && l.trim_start_matches('#').split_whitespace().next() == Some(step)
        })
}

/// Every section that `cell` names, `<file>.md §<n>` or `ERRATA §<n>`, as (file, §n).
fn section_refs(cell: &str) -> Vec<(String, String)> {
    let words: Vec<&str> = cell.split_whitespace().collect();
    let mut out = Vec::new();
    for pair in words.windows(2) {
        let word = pair[0].trim_start_matches(['[', '(']);
        let file = if word == "ERRATA" {
            "ERRATA.md"
        } else if word.ends_with(".md") {
            word
        } else {
            continue;
        };
        let Some(rest) = pair[1].strip_prefix('§') else {
            continue;
        };
        let n: String = rest.chars().take_while(|c| c.is_alphanumeric()).collect();
        out.push((file.to_owned(), format!("§{n}")));
    }
    out
}

/// Checks proofs/README.md §eqs: each of eqs. (1)–(27) and Theorem 1 has exactly one row of six
/// cells; its Code item names no file; its Proof cell links `[<file>.md §<n>](<file>.md)`, at least
/// one, for proof files that exist and steps they have; every other section it names (in the
/// Printed form: ERRATA, the default rules) exists; its Test cell is "none" or cites tests, each
/// listed in the table row of one of its proof sections. That the cited tests exist is
/// `proofs_cite_only_existing_tests`, which reads every `proofs/*.md`, this file included.
#[test]
fn every_equation_has_a_row() {
    let proofs = Path::new(ROOT).join("proofs");
    let readme = read(&proofs.join("README.md"));
    let rows = section(&readme, "## §eqs");
    assert!(!rows.is_empty(), "proofs/README.md has no section §eqs");
    let mut problems = Vec::new();
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let table = rows
        .iter()
        .filter(|l| l.starts_with('|') && !l.starts_with("| Eq.") && !l.starts_with("|---"));
    for row in table {
        let cells = cells(row);
        let [eq, _what, code, proof, tests, printed] = cells.as_slice() else {
            problems.push(format!("not six cells: {row}"));
            continue;
        };
        *count.entry(eq.clone()).or_default() += 1;
        if code.is_empty() || code.contains("src/") || code.contains(".rs") {
            problems.push(format!(
                "{eq}: the Code item is empty or names a file: {code}"
            ));
        }
        let proof_refs = section_refs(proof);
        if proof_refs.is_empty() {
            problems.push(format!("{eq}: the Proof cell names no section"));
        }
        for (file, step) in &proof_refs {
            if !proof.contains(&format!("[{file} {step}]({file})")) {
                problems.push(format!(
                    "{eq}: {file} {step} is not linked as [{file} {step}]({file})"
                ));
            }
        }
        for (file, step) in proof_refs.iter().chain(&section_refs(printed)) {
            let path = proofs.join(file);
            if !path.exists() {
                problems.push(format!("{eq} names {file}, which does not exist"));
            } else if !has_step(&read(&path), step) {
                problems.push(format!("{eq} names {file} {step}, which it does not have"));
            }
        }
        let cited = test_citations(tests);
        if cited.is_empty() && tests != "none" {
            problems.push(format!(
                "{eq}: the Test cell is neither \"none\" nor a test: {tests}"
            ));
        }
        for (file, name) in cited {
            let needle = format!("tests/{file}::{name}`");
            let listed = proof_refs.iter().any(|(proof_file, step)| {
                let path = proofs.join(proof_file);
                path.exists()
                    && step_rows(&read(&path), step)
                        .iter()
                        .any(|r| r.contains(&needle))
            });
            if !listed {
                problems.push(format!(
                    "{eq} cites tests/{file}::{name}, which no table row of its proof sections lists"
                ));
            }
        }
    }
    let want: Vec<String> = (1..=LAST_EQUATION)
        .map(|n| format!("({n})"))
        .chain(std::iter::once("Thm 1".to_owned()))
        .collect();
    for eq in &want {
        let n = count.get(eq).copied().unwrap_or(0);
        if n != 1 {
            problems.push(format!("{eq} has {n} rows, not 1"));
        }
    }
    for eq in count.keys().filter(|eq| !want.contains(eq)) {
        problems.push(format!("a row for {eq}, which the paper does not number"));
    }
    assert!(
        problems.is_empty(),
        "proofs/README.md §eqs:\n{}",
        problems.join("\n")
    );
}

/// The text of the section `## <title>` of a markdown file, up to the next `## ` heading.
fn markdown_section<'t>(text: &'t str, title: &str) -> Option<&'t str> {
    let head = format!("## {title}\n");
    let start = text.find(&head)? + head.len();
    let rest = &text[start..];
    Some(rest.find("\n## ").map_or(rest, |end| &rest[..end]))
}

/// The numbers n of the items `n. ` that start a line of `text`.
fn numbered_items(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let (n, rest) = l.split_once(". ")?;
            (!n.is_empty() && n.chars().all(|c| c.is_ascii_digit()) && !rest.is_empty())
                .then(|| n.to_owned())
        })
        .collect()
}

/// The rows of a proof's table: the lines that start `| §` or `| N` (a withdrawn claim).
fn table_rows(text: &str) -> Vec<&str> {
    text.lines()
        .filter(|l| l.starts_with("| §") || l.starts_with("| N"))
        .collect()
}

/// Whether a table row is for step `step` (`§3`, `§3 ◇`, `N1`; not `§31`).
fn row_is_for(row: &str, step: &str) -> bool {
    row.strip_prefix("| ")
        .and_then(|r| r.strip_prefix(step))
        .is_some_and(|r| r.starts_with(' ') || r.starts_with('|'))
}

/// Whether the last column of a table row names what checks its claim: a test
/// (`tests/<file>.rs::<name>` or a `src/` unit test), an entry of ERRATA.md (each names its own
/// test), or the mutation run (`the whole suite`, `see each entry`); a ◇ row (measured only) may
/// instead name the bench or the command that measures it (`benches`, `(measured: …)`).
fn row_names_a_check(row: &str) -> bool {
    let cols: Vec<&str> = row.split('|').map(str::trim).collect();
    let step = cols.get(1).copied().unwrap_or("");
    let test = cols
        .get(cols.len().saturating_sub(2))
        .copied()
        .unwrap_or("");
    let code = cols
        .get(cols.len().saturating_sub(3))
        .copied()
        .unwrap_or("");
    let measured =
        step.contains('◇') && (test.contains("benches") || test.starts_with("(measured:"));
    (test.contains("tests/") && test.contains("::"))
        || (test.contains(BROWSER_TESTS) && test.contains(" › "))
        || test.contains("`src/")
        || test.contains("ERRATA.md §")
        || test.contains("the whole suite")
        || code.contains("see each entry")
        || measured
}

/// Checks proofs/README.md §index: a claim is never stated without a table row. Every numbered
/// item n of a proof's Statement has a row `| §n` in that file's table, every entry `N<k>` of a
/// "Not claimed" list has a row `| N<k>` (its counterexample's test), and every row names what
/// checks it (`row_names_a_check`).
#[test]
fn every_statement_has_a_table_row_that_names_its_test() {
    let mut problems = Vec::new();
    for (name, text) in proof_texts() {
        let rows = table_rows(&text);
        if let Some(statement) = markdown_section(&text, "Statement") {
            for n in numbered_items(statement) {
                let step = format!("§{n}");
                if !rows.iter().any(|r| row_is_for(r, &step)) {
                    problems.push(format!("{name}: Statement {n} has no row `| {step}`"));
                }
            }
        }
        if let Some(withdrawn) = markdown_section(&text, "Not claimed") {
            for entry in withdrawn.lines().filter_map(|l| l.strip_prefix("- **N")) {
                let k: String = entry.chars().take_while(char::is_ascii_digit).collect();
                let step = format!("N{k}");
                if !rows.iter().any(|r| row_is_for(r, &step)) {
                    problems.push(format!("{name}: not-claimed entry {step} has no row"));
                }
            }
        }
        for row in &rows {
            if !row_names_a_check(row) {
                problems.push(format!("{name}: the row `{row}` names no test"));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "claims without a test row:\n{}",
        problems.join("\n")
    );
}

/// Checks proofs/README.md §index: the README's "What is verified" table lists a claim only with
/// a proof row. Each of its rows links a proof file that exists, and every `tests/<file>.rs` the
/// row lists is cited in that proof's table, so no test file is listed against a proof that does
/// not name it.
#[test]
fn readme_lists_only_claims_with_a_proof_row() {
    let readme = read(&Path::new(ROOT).join("README.md"));
    let table =
        markdown_section(&readme, "What is verified").expect("README has `## What is verified`");
    let mut problems = Vec::new();
    let mut rows = 0;
    for row in table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| Claim"))
    {
        rows += 1;
        let Some(link) = row
            .split("](proofs/")
            .nth(1)
            .and_then(|r| r.split(')').next())
        else {
            problems.push(format!("README row links no proof: {row}"));
            continue;
        };
        let path = Path::new(ROOT).join("proofs").join(link);
        if !path.exists() {
            problems.push(format!("README links proofs/{link}, which does not exist"));
            continue;
        }
        let proof = read(&path);
        let cited: String = proof
            .lines()
            .filter(|l| l.starts_with("| "))
            .collect::<Vec<_>>()
            .join("\n");
        for file in row
            .split("`tests/")
            .skip(1)
            .filter_map(|r| r.split('`').next())
        {
            if !cited.contains(&format!("tests/{file}::")) {
                problems.push(format!(
                    "README lists tests/{file} with proofs/{link}, whose table cites none of its tests"
                ));
            }
        }
    }
    assert!(rows > 0, "the README's table has no rows");
    assert!(
        problems.is_empty(),
        "README rows without a proof row:\n{}",
        problems.join("\n")
    );
}

/// The numbered items of a proof's Statement, as (n, text): an item starts with `n. ` at the start
/// of a line and goes on over the indented and blank lines after it.
fn statement_items(text: &str) -> Vec<(String, String)> {
    let Some(statement) = markdown_section(text, "Statement") else {
        return Vec::new();
    };
    let mut items: Vec<(String, String)> = Vec::new();
    let mut open = false;
    for line in statement.lines() {
        if let Some((n, rest)) = line.split_once(". ")
            && !n.is_empty()
            && n.chars().all(|c| c.is_ascii_digit())
        {
            items.push((n.to_owned(), rest.to_owned()));
            open = true;
        } else if open && (line.starts_with(' ') || line.trim().is_empty()) {
            let item = items.last_mut().expect("an open item");
            item.1.push('\n');
            item.1.push_str(line);
        } else {
            open = false;
        }
    }
    items
}

/// Whether a table row marks its claim ◇ (measured only), in its Step or its Claim cell.
fn row_is_measured(row: &str) -> bool {
    cells(row).iter().take(2).any(|c| c.contains('◇'))
}

/// Checks proofs/README.md §index: a Statement item is one of proved, ◇ measured with its domain,
/// or not claimed. An item that contains ◇ has a table row marked ◇, and an item with a row marked
/// ◇ contains ◇, so a measured claim is marked where it is stated and where it is checked; every ◇
/// of an item is followed by figures (a number before the next ◇), the domain and the measured
/// values; the withdrawn claims are the "Not claimed" entries, whose rows
/// `every_statement_has_a_table_row_that_names_its_test` checks.
#[test]
fn every_statement_is_proved_measured_or_withdrawn() {
    let mut problems = Vec::new();
    for (name, text) in proof_texts() {
        for (n, item) in statement_items(&text) {
            let step = format!("§{n}");
            let rows = rows_of_step(&text, &step);
            let item_measured = item.contains('◇');
            let row_measured = rows.iter().any(|r| row_is_measured(r));
            if item_measured && !row_measured {
                problems.push(format!(
                    "{name} {step}: the Statement marks ◇, no row of {step} does"
                ));
            }
            if row_measured && !item_measured {
                problems.push(format!(
                    "{name} {step}: a row marks ◇, the Statement item does not"
                ));
            }
            for after in item.split('◇').skip(1) {
                if !after.chars().any(|c| c.is_ascii_digit()) {
                    let head: String = after.chars().take(60).collect();
                    problems.push(format!(
                        "{name} {step}: a ◇ claim states no figures or domain: ◇{head}…"
                    ));
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "Statements whose marks disagree:\n{}",
        problems.join("\n")
    );
}

/// Every `<file>.md §<n>` (and `ERRATA §<n>`) that `text` names, as (file, §n); a range
/// `§3–§5` names each of its ends.
fn proof_refs(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let words: Vec<&str> = text.split_whitespace().collect();
    for pair in words.windows(2) {
        // A markdown link names its target: the part after `](`.
        let word = pair[0].rsplit("](").next().unwrap_or(pair[0]);
        let word = word
            .trim_start_matches(['[', '(', '`', '"'])
            .trim_end_matches([']', ')', ',', '`', ':']);
        let file = word.rsplit('/').next().unwrap_or(word);
        let file = if file == "ERRATA" {
            "ERRATA.md"
        } else if file.ends_with(".md") && file.len() > 3 {
            file
        } else {
            continue;
        };
        let Some(rest) = pair[1].strip_prefix('§') else {
            continue;
        };
        for part in rest.split('–') {
            let n: String = part
                .trim_start_matches('§')
                .chars()
                .take_while(|c| c.is_alphanumeric())
                .collect();
            if !n.is_empty() {
                out.push((file.to_owned(), format!("§{n}")));
            }
        }
    }
    out
}

/// Whether the proof file with the text `text` has the section `step`: a Statement item, a table
/// row, a "Not claimed" entry or a heading (`§Statement` names the heading `## Statement`).
fn has_section(text: &str, step: &str) -> bool {
    let n = step.trim_start_matches('§');
    has_step(text, step)
        || text.lines().any(|l| l.strip_prefix("## ") == Some(n))
        || !rows_of_step(text, step).is_empty()
        || statement_items(text).iter().any(|(k, _)| k == n)
}

/// The source files under `dir` with extension `ext`, recursively.
fn files_under(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.expect("directory entry").path();
        if path.is_dir() {
            files_under(&path, ext, out);
        } else if path.extension().is_some_and(|x| x == ext) {
            out.push(path);
        }
    }
}

/// Checks proofs/README.md §index: every proof reference in the sources names an existing file and
/// section. Each `<file>.md §<n>` (and `ERRATA §<n>`) in `src/`, `cli/src/`, `tests/`,
/// `cli/tests/`, `benches/`, `examples/`, the top-level README and `proofs/` names a file of
/// `proofs/` (or, for README.md, the index `proofs/README.md`) that has the section: a Statement
/// item, a table row, a "Not claimed" entry or a heading; and every `.md` file the sources name
/// is in the repository.
#[test]
fn every_proof_reference_names_an_existing_section() {
    let root = Path::new(ROOT);
    let mut sources = Vec::new();
    for dir in [
        "src",
        "cli/src",
        "tests",
        "cli/tests",
        "ffi/src",
        "ffi/tests",
        "python/src",
        "benches",
        "examples",
    ] {
        files_under(&root.join(dir), "rs", &mut sources);
    }
    files_under(&root.join("proofs"), "md", &mut sources);
    sources.push(root.join("README.md"));
    sources.sort();
    let mut problems = Vec::new();
    for source in &sources {
        let text = read(source);
        let shown = source.strip_prefix(root).unwrap_or(source).display();
        for (file, step) in proof_refs(&text) {
            let path = root.join("proofs").join(&file);
            if !path.exists() {
                problems.push(format!("{shown} names {file} {step}: no proofs/{file}"));
            } else if !has_section(&read(&path), &step) {
                problems.push(format!(
                    "{shown} names {file} {step}, which it does not have"
                ));
            }
        }
        // A file named without a section must exist too (proofs/, or the top level).
        for word in text.split(|c: char| c.is_whitespace() || "()[]`\",;:".contains(c)) {
            let Some(stem) = word.strip_suffix(".md") else {
                continue;
            };
            let file = word.rsplit('/').next().unwrap_or(word);
            if stem.is_empty() || file.starts_with('<') || file.contains('*') {
                continue;
            }
            let exists = root.join(word).exists()
                || root.join("proofs").join(file).exists()
                || root.join(file).exists()
                || source.parent().is_some_and(|d| d.join(word).exists());
            if !exists {
                problems.push(format!(
                    "{shown} names {word}, which is not in the repository"
                ));
            }
        }
    }
    problems.sort();
    problems.dedup();
    assert!(
        problems.is_empty(),
        "proof references that name no section:\n{}",
        problems.join("\n")
    );
}

/// The parts of a README claim cell: its text split at `; ` outside parentheses.
fn claim_segments(cell: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut depth = 0_i32;
    let mut chars = cell.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ';' if depth == 0 && chars.peek() == Some(&' ') => {
                chars.next();
                out.push(String::new());
                continue;
            }
            _ => {}
        }
        out.last_mut().expect("a segment").push(c);
    }
    out.into_iter().map(|s| s.trim().to_owned()).collect()
}

/// The sections of its own proof that a README claim names: each `§<n>` (a range `§3–§5` names
/// every section between) and each `N<k>` not preceded by a file name, which names its own file.
fn own_refs(segment: &str) -> Vec<String> {
    let words: Vec<&str> = segment.split_whitespace().collect();
    let mut out = Vec::new();
    for (i, word) in words.iter().enumerate() {
        let before = i.checked_sub(1).map_or("", |j| words[j]);
        if before.contains(".md") || before.trim_start_matches(['(', '[']) == "ERRATA" {
            continue;
        }
        let word = word.trim_start_matches(['(', '[']);
        if let Some(rest) = word.strip_prefix('§') {
            let ends: Vec<String> = rest
                .split('–')
                .map(|p| {
                    p.trim_start_matches('§')
                        .chars()
                        .take_while(char::is_ascii_alphanumeric)
                        .collect()
                })
                .collect();
            match (ends.first(), ends.get(1)) {
                (Some(a), Some(b)) => match (a.parse::<u32>(), b.parse::<u32>()) {
                    (Ok(a), Ok(b)) => out.extend((a..=b).map(|n| format!("§{n}"))),
                    _ => out.extend([format!("§{a}"), format!("§{b}")]),
                },
                (Some(a), None) if !a.is_empty() => out.push(format!("§{a}")),
                _ => {}
            }
        } else {
            let k: String = word.trim_end_matches([',', ')', ';', ':', '.']).to_owned();
            if k.len() > 1 && k.starts_with('N') && k[1..].chars().all(|c| c.is_ascii_digit()) {
                out.push(k);
            }
        }
    }
    out
}

/// Checks proofs/README.md §index: the README's "What is verified" table marks what its proofs
/// mark. Each claim of a row (its claim cell split at `; `) names the sections of the row's proof
/// that state it (`§n`, a range `§n–§m`, or a withdrawn `N<k>`), each of which the proof has; a
/// claim that names a Statement item marked ◇ carries ◇, and one that names an item with
/// exceptions carries ◇ or says "except".
#[test]
fn readme_rows_mark_what_their_proofs_mark() {
    let readme = read(&Path::new(ROOT).join("README.md"));
    let table =
        markdown_section(&readme, "What is verified").expect("README has `## What is verified`");
    let mut problems = Vec::new();
    for row in table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| Claim"))
    {
        let cells = cells(row);
        let Some(link) = row
            .split("](proofs/")
            .nth(1)
            .and_then(|r| r.split(')').next())
        else {
            continue; // readme_lists_only_claims_with_a_proof_row reports it
        };
        let Ok(proof) = fs::read_to_string(Path::new(ROOT).join("proofs").join(link)) else {
            continue;
        };
        let items = statement_items(&proof);
        for segment in claim_segments(&cells[0]) {
            let refs = own_refs(&segment);
            if refs.is_empty() {
                problems.push(format!("{link}: the claim `{segment}` names no section"));
            }
            for step in refs {
                if !has_section(&proof, &step) && !rows_of_step(&proof, &step).iter().any(|_| true)
                {
                    problems.push(format!(
                        "{link}: the claim `{segment}` names {step}, absent"
                    ));
                    continue;
                }
                let n = step.trim_start_matches('§');
                let Some((_, item)) = items.iter().find(|(k, _)| k == n) else {
                    continue;
                };
                if item.contains('◇') && !segment.contains('◇') {
                    problems.push(format!(
                        "{link}: the claim `{segment}` summarises {step}, marked ◇, without ◇"
                    ));
                }
                if item.to_lowercase().contains("except")
                    && !segment.contains('◇')
                    && !segment.contains("except")
                {
                    problems.push(format!(
                        "{link}: the claim `{segment}` summarises {step}, which has exceptions, \
                         without ◇ or \"except\""
                    ));
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "README claims that say more than their proofs:\n{}",
        problems.join("\n")
    );
}

/// The folder of the browser tests (node's test runner): `test("<name>", …)` in `*.test.mjs`.
const BROWSER_TESTS: &str = "cli/view/test/";

/// Every browser test as (file, name).
fn browser_tests() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for path in files(BROWSER_TESTS, "mjs") {
        let file = path
            .file_name()
            .expect("file name")
            .to_string_lossy()
            .into_owned();
        if !file.ends_with(".test.mjs") {
            continue;
        }
        let text = read(&path);
        for rest in text.split("test(\"").skip(1) {
            if let Some(name) = rest.split('"').next() {
                out.push((file.clone(), name.to_owned()));
            }
        }
    }
    out
}

/// Every browser test cited in a proof as `` `cli/view/test/<file> › <name>` ``, as (proof, file,
/// name).
fn browser_citations() -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    for (proof_name, text) in proof_texts() {
        for cite in text.split(BROWSER_TESTS).skip(1) {
            let cite = cite.split('`').next().unwrap_or("");
            // A `.mjs` file: the pattern `<file> › <test name>` in the prose is no citation.
            if let Some((file, name)) = cite.split_once(" › ").filter(|(f, _)| f.ends_with(".mjs"))
            {
                out.push((proof_name.clone(), file.to_owned(), name.to_owned()));
            }
        }
    }
    out
}

/// Checks proofs/README.md §index: every browser test a proof cites exists in its file, and every
/// browser test is cited by a proof.
#[test]
fn browser_tests_and_proofs_cite_each_other() {
    let tests = browser_tests();
    let cited = browser_citations();
    assert!(
        !tests.is_empty(),
        "no browser test found in {BROWSER_TESTS}"
    );
    let mut problems = Vec::new();
    for (proof, file, name) in &cited {
        if !tests.iter().any(|(f, n)| f == file && n == name) {
            problems.push(format!(
                "{proof} cites {BROWSER_TESTS}{file} › {name}, which does not exist"
            ));
        }
    }
    for (file, name) in &tests {
        if !cited.iter().any(|(_, f, n)| f == file && n == name) {
            problems.push(format!(
                "{BROWSER_TESTS}{file} › {name} is cited by no proof"
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "browser tests:\n{}",
        problems.join("\n")
    );
}
