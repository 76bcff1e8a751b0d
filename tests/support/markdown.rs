//! Reading the project's Markdown pages (`docs/*.md`, the README) in tests: their fenced
//! blocks and their tables, so that what they show is checked against the code.
#![allow(dead_code)] // each test uses the part it needs

use std::path::{Path, PathBuf};

/// The repository's root.
pub fn root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    // This file is included by the root package's tests and by wmr-cli's.
    if here.join("docs").is_dir() { here.to_path_buf() } else { here.join("..") }
}

/// A page of `docs/`, by file name.
pub fn page(name: &str) -> String {
    let path = root().join("docs").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every page of `docs/`: (file name, text), in name order.
pub fn pages() -> Vec<(String, String)> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .collect();
    names.sort();
    names.into_iter().map(|n| (n.clone(), page(&n))).collect()
}

/// A fenced block: its info string (`yaml`, `yaml fragment`, `console`, ...), its
/// text, and the line of its opening fence (1-based).
#[derive(Clone, Debug)]
pub struct Block {
    pub info: String,
    pub body: String,
    pub line: usize,
}

/// The fenced blocks of a page, in order.
pub fn blocks(doc: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in doc.lines().enumerate() {
        match &mut open {
            None => {
                if let Some(info) = line.strip_prefix("```") {
                    open = Some(Block {
                        info: info.trim().to_string(),
                        body: String::new(),
                        line: i + 1,
                    });
                }
            }
            Some(b) => {
                if line == "```" {
                    out.push(open.take().unwrap());
                } else {
                    b.body.push_str(line);
                    b.body.push('\n');
                }
            }
        }
    }
    assert!(open.is_none(), "a fenced block is not closed");
    out
}

/// The rows of the first table after the heading line `heading` (exactly), without its
/// header and separator rows; each row's cells trimmed.
pub fn table(doc: &str, heading: &str) -> Vec<Vec<String>> {
    let mut lines = doc.lines().skip_while(|l| *l != heading);
    assert!(lines.next().is_some(), "no heading {heading:?}");
    let rows: Vec<Vec<String>> = lines
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let inner = l.trim().trim_start_matches('|').trim_end_matches('|');
            split_cells(inner)
        })
        .collect();
    assert!(rows.len() >= 2, "no table after {heading:?}");
    rows[2..].to_vec()
}

/// Cells split on `|` outside backticks (a cell may show `a | b` in code); `\|` is a
/// `|` of the text.
fn split_cells(inner: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut in_code = false;
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => cell.push(chars.next().unwrap()),
            '`' => {
                in_code = !in_code;
                cell.push(c);
            }
            '|' if !in_code => cells.push(std::mem::take(&mut cell).trim().to_string()),
            _ => cell.push(c),
        }
    }
    cells.push(cell.trim().to_string());
    cells
}

/// The code spans of a cell: "`a`, `b` or `c`" -> ["a", "b", "c"].
pub fn code(cell: &str) -> Vec<String> {
    cell.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The first code span of a cell.
pub fn key(cell: &str) -> String {
    code(cell).into_iter().next().unwrap_or_else(|| panic!("no code span in {cell:?}"))
}
