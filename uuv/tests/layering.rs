//! The module layers of the crate doc (uuv/src/lib.rs, "Module layers") hold: every module
//! imports only from the modules before it in that list, so no import circle can come back.
//!
//! The check reads the sources. Comments, doc comments and string and char literals are
//! dropped first (a doc link or a message naming a module is no import); then every
//! `crate::name` path (in a `use` or in an expression, `crate::{a, b}` groups included) and
//! every `super::` path that climbs to the crate root is resolved to the top-level module it
//! names. A name of the crate root is either one of lib.rs's own items (allowed everywhere) or
//! a re-export `pub use module::...` (counted as that module). `super::` inside a module
//! (`use super::*` in `mod tests`, `super::ftdsmc` in control/bounds.rs) stays in the module.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// A token of Rust source, with its line: an identifier (or keyword, or number), `::`, or one
/// punctuation character.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    PathSep,
    Punct(char),
}

/// Tokens of `src` without comments and literals.
fn tokens(src: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = src.chars().collect();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    let ident_char = |ch: char| ch.is_alphanumeric() || ch == '_';
    // Skips a quoted literal from the opening quote at i (escapes honoured).
    let skip_quoted = |i: &mut usize, line: &mut usize, quote: char| {
        *i += 1;
        while *i < c.len() && c[*i] != quote {
            if c[*i] == '\\' {
                *i += 1;
            }
            if *i < c.len() && c[*i] == '\n' {
                *line += 1;
            }
            *i += 1;
        }
        *i += 1;
    };
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' {
            skip_quoted(&mut i, &mut line, '"');
        } else if ch == '\'' {
            // A char literal ('x', '\n', '\u{7f}') or a lifetime or label ('a, 'static).
            if c.get(i + 1) == Some(&'\\') || c.get(i + 2) == Some(&'\'') {
                skip_quoted(&mut i, &mut line, '\'');
            } else {
                i += 1;
            }
        } else if ident_char(ch) {
            let start = i;
            while i < c.len() && ident_char(c[i]) {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            let raw_prefix = matches!(word.as_str(), "r" | "br" | "cr");
            let mut hashes = 0;
            while raw_prefix && c.get(i + hashes) == Some(&'#') {
                hashes += 1;
            }
            if raw_prefix && c.get(i + hashes) == Some(&'"') {
                // A raw string: up to the quote followed by as many '#'.
                i += hashes + 1;
                while i < c.len()
                    && !(c[i] == '"' && (1..=hashes).all(|k| c.get(i + k) == Some(&'#')))
                {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
                i += hashes + 1;
            } else if matches!(word.as_str(), "b" | "c") && c.get(i) == Some(&'"') {
                skip_quoted(&mut i, &mut line, '"');
            } else if word == "b" && c.get(i) == Some(&'\'') {
                skip_quoted(&mut i, &mut line, '\'');
            } else {
                out.push((Tok::Ident(word), line));
            }
        } else if ch == ':' && c.get(i + 1) == Some(&':') {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

fn ident(t: Option<&(Tok, usize)>) -> Option<&str> {
    match t {
        Some((Tok::Ident(s), _)) => Some(s),
        _ => None,
    }
}

/// The first name of each item of the `{...}` group opening at `toks[i]`: `{a, b::c, d::{e}}`
/// gives a, b, d.
fn group_heads(toks: &[(Tok, usize)], mut i: usize) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut expect_head = true;
    while i < toks.len() {
        match &toks[i].0 {
            Tok::Punct('{') => {
                depth += 1;
                if depth == 1 {
                    expect_head = true;
                }
            }
            Tok::Punct('}') => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            Tok::Punct(',') if depth == 1 => expect_head = true,
            Tok::Ident(s) if depth == 1 && expect_head => {
                heads.push(s.clone());
                expect_head = false;
            }
            _ => {}
        }
        i += 1;
    }
    heads
}

/// The top-level names a source file reaches at the crate root, with their lines. `module` is
/// the file's module path (`["control", "bounds"]` for control/bounds.rs).
fn root_references(src: &str, module: &[String]) -> Vec<(String, usize)> {
    let toks = tokens(src);
    let mut refs = Vec::new();
    // Inline modules (`mod tests { ... }`) open at a brace depth.
    let (mut depth, mut inline): (usize, Vec<(String, usize)>) = (0, Vec::new());
    let mut i = 0;
    while i < toks.len() {
        let (tok, line) = &toks[i];
        match tok {
            Tok::Punct('{') => depth += 1,
            Tok::Punct('}') => {
                depth -= 1;
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
            }
            Tok::Ident(kw) if kw == "mod" => {
                if let (Some(name), Some((Tok::Punct('{'), _))) =
                    (ident(toks.get(i + 1)), toks.get(i + 2))
                {
                    inline.push((name.to_string(), depth));
                }
            }
            Tok::Ident(kw) if kw == "crate" || kw == "super" => {
                // Climb: `crate::` is the root, each `super::` one module up.
                let mut path: Vec<String> = module
                    .iter()
                    .cloned()
                    .chain(inline.iter().map(|(n, _)| n.clone()))
                    .collect();
                let mut j = i;
                if kw == "crate" {
                    path.clear();
                    j += 1;
                } else {
                    while ident(toks.get(j)) == Some("super")
                        && toks.get(j + 1).map(|t| &t.0) == Some(&Tok::PathSep)
                    {
                        path.pop();
                        j += 2;
                    }
                    if j == i {
                        // `pub(super)`: no path.
                        i += 1;
                        continue;
                    }
                    j -= 1;
                }
                let at_root = path.is_empty();
                if toks.get(j).map(|t| &t.0) == Some(&Tok::PathSep) && j > i {
                    if at_root {
                        match toks.get(j + 1) {
                            Some((Tok::Ident(name), _)) => refs.push((name.clone(), *line)),
                            Some((Tok::Punct('{'), _)) => {
                                for name in group_heads(&toks, j + 1) {
                                    refs.push((name, *line));
                                }
                            }
                            _ => {}
                        }
                    }
                    i = j;
                }
            }
            _ => {}
        }
        i += 1;
    }
    refs
}

/// The documented order: the numbered list "1. [`math`]: ..." of lib.rs's crate doc.
fn documented_layers(lib: &str) -> Vec<String> {
    lib.lines()
        .filter_map(|l| l.strip_prefix("//! "))
        .filter_map(|l| {
            let (n, rest) = l.split_once(". [`")?;
            (!n.is_empty() && n.chars().all(|c| c.is_ascii_digit())).then_some(())?;
            Some(rest.split_once("`]")?.0.to_string())
        })
        .collect()
}

/// The names a use tree starting at `toks[*i]` binds: `a::b` binds b, `a::b as c` c,
/// `a::{b, c::{d, e}}` b, d and e (a glob binds nothing we can name).
fn bound_names(toks: &[(Tok, usize)], i: &mut usize, out: &mut Vec<String>) {
    loop {
        match toks.get(*i).map(|t| &t.0) {
            Some(Tok::Ident(name)) => {
                *i += 1;
                match toks.get(*i).map(|t| &t.0) {
                    Some(Tok::PathSep) => *i += 1,
                    Some(Tok::Ident(kw)) if kw == "as" => {
                        out.extend(ident(toks.get(*i + 1)).map(str::to_string));
                        *i += 2;
                        return;
                    }
                    _ => {
                        out.push(name.clone());
                        return;
                    }
                }
            }
            Some(Tok::Punct('{')) => {
                *i += 1;
                while let Some(t) = toks.get(*i) {
                    match t.0 {
                        Tok::Punct('}') => {
                            *i += 1;
                            return;
                        }
                        Tok::Punct(',') => *i += 1,
                        _ => {
                            let before = *i;
                            bound_names(toks, i, out);
                            if *i == before {
                                *i += 1;
                            }
                        }
                    }
                }
                return;
            }
            _ => return,
        }
    }
}

/// What lib.rs declares: its modules (`mod name;`), the names it re-exports from them
/// (name -> module) and its own items.
fn root_names(lib: &str) -> (Vec<String>, BTreeMap<String, String>, Vec<String>) {
    let toks = tokens(lib);
    let (mut modules, mut uses, mut own) = (Vec::new(), Vec::new(), Vec::new());
    for (i, (tok, _)) in toks.iter().enumerate() {
        let Tok::Ident(kw) = tok else { continue };
        let next = ident(toks.get(i + 1));
        match kw.as_str() {
            "mod" if toks.get(i + 2).map(|t| &t.0) == Some(&Tok::Punct(';')) => {
                modules.extend(next.map(str::to_string))
            }
            "use" => {
                let Some(from) = next else { continue };
                let mut names = Vec::new();
                bound_names(&toks, &mut (i + 1), &mut names);
                uses.extend(names.into_iter().map(|n| (n, from.to_string())));
            }
            "const" | "static" | "type" | "fn" | "struct" | "enum" | "trait" | "macro_rules" => {
                own.extend(next.map(str::to_string))
            }
            _ => {}
        }
    }
    let reexports = uses
        .into_iter()
        .filter(|(_, from)| modules.contains(from))
        .collect();
    (modules, reexports, own)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file under src: control/bounds.rs is control::bounds, control/mod.rs
/// is control.
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// Every import against the layers, as "file:line: module imports name (layer ...)".
fn violations(lib: &str, files: &[(Vec<String>, String, String)]) -> Vec<String> {
    let layers = documented_layers(lib);
    let (modules, reexports, own) = root_names(lib);
    let rank = |m: &str| layers.iter().position(|l| l == m);
    let mut bad = Vec::new();
    let (mut sorted_layers, mut sorted_modules) = (layers.clone(), modules.clone());
    sorted_layers.sort();
    sorted_modules.sort();
    if sorted_layers != sorted_modules {
        bad.push(format!(
            "lib.rs: the documented layers {layers:?} are not the modules {modules:?}"
        ));
    }
    for (module, shown, src) in files {
        let top = &module[0];
        let Some(own_rank) = rank(top) else {
            bad.push(format!("{shown}: module {top} is in no documented layer"));
            continue;
        };
        for (name, line) in root_references(src, module) {
            let target = if modules.contains(&name) {
                name.clone()
            } else if let Some(m) = reexports.get(&name) {
                m.clone()
            } else if own.contains(&name) {
                continue;
            } else {
                bad.push(format!(
                    "{shown}:{line}: crate::{name} is neither a module nor an item of lib.rs"
                ));
                continue;
            };
            if target == *top {
                continue;
            }
            match rank(&target) {
                Some(r) if r < own_rank => {}
                _ => bad.push(format!(
                    "{shown}:{line}: {top} (layer {}) imports {target} via crate::{name}, \
                     which is not below it",
                    own_rank + 1
                )),
            }
        }
    }
    bad
}

#[test]
fn every_module_imports_only_from_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = fs::read_to_string(src.join("lib.rs")).unwrap();
    let mut paths = Vec::new();
    rust_files(&src, &mut paths);
    paths.sort();
    let files: Vec<_> = paths
        .iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "lib.rs") || p.parent() != Some(&src))
        .map(|p| {
            let rel = p.strip_prefix(&src).unwrap();
            let shown = format!("uuv/src/{}", rel.display());
            (module_path(rel), shown, fs::read_to_string(p).unwrap())
        })
        .collect();
    assert!(
        documented_layers(&lib).len() >= 10,
        "no layer list found in lib.rs's crate doc: {:?}",
        documented_layers(&lib)
    );
    let bad = violations(&lib, &files);
    assert!(
        bad.is_empty(),
        "imports against the module layers (uuv/src/lib.rs, \"Module layers\"):\n{}",
        bad.join("\n")
    );
}

/// The checker itself, on small sources: what must be flagged and what must not.
#[test]
fn the_check_sees_circles_and_ignores_comments_literals_and_inner_super() {
    let lib = "//! 1. [`low`]: a;\n//! 2. [`mid`]: b;\n//! 3. [`high`]: c;\n\
               pub mod high;\npub mod low;\npub mod mid;\n\
               pub use mid::{Thing, other::Deep};\npub type Vector5 = f64;\n";
    let file = |m: &[&str], src: &str| {
        let module: Vec<String> = m.iter().map(|s| s.to_string()).collect();
        (module.clone(), module.join("/"), src.to_string())
    };
    let ok = [
        file(
            &["low"],
            "//! see [`crate::high::X`]\nuse crate::Vector5;\n\
             fn f() -> &'static str { let _c = '{'; \"crate::high\" }\n\
             const R: &str = r#\"crate::mid \"# ;\n\
             /* crate::high /* nested */ crate::mid */\n\
             #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::low::f;\n}\n",
        ),
        file(
            &["mid", "sub"],
            "use super::sibling;\nuse crate::{Vector5, low::{a, b}};\npub(super) fn g() {}\n",
        ),
        file(
            &["high"],
            "use crate::{mid, Thing};\nfn h() { crate::low::f(); }\n",
        ),
    ];
    assert_eq!(violations(lib, &ok), Vec::<String>::new());

    let bad = [
        file(&["low"], "fn f() { crate::mid::g() }\n"),
        file(&["low"], "use crate::{Vector5, Deep};\n"),
        file(&["mid"], "use super::high::h;\n"),
        file(
            &["mid", "sub"],
            "mod inner {\n    use super::super::super::high;\n}\n",
        ),
        file(&["mid"], "use crate::nowhere;\n"),
        file(&["elsewhere"], "\n"),
    ];
    let found = violations(lib, &bad);
    assert_eq!(found.len(), bad.len(), "{found:#?}");
    for (want, got) in [
        "low:1: low (layer 1) imports mid via crate::mid",
        "low:1: low (layer 1) imports mid via crate::Deep",
        "mid:1: mid (layer 2) imports high via crate::high",
        "mid/sub:2: mid (layer 2) imports high via crate::high",
        "mid:1: crate::nowhere is neither",
        "elsewhere: module elsewhere is in no documented layer",
    ]
    .iter()
    .zip(&found)
    {
        assert!(got.starts_with(want), "{got:?} should start with {want:?}");
    }

    let unlisted = "//! 1. [`low`]: a;\npub mod low;\npub mod extra;\n";
    assert_eq!(violations(unlisted, &[]).len(), 1);
}
