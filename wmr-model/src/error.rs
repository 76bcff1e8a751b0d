//! Located diagnostics: every rejection names the file, line, column and wheel.

use std::fmt;

/// One problem found in a description, with where it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file as the user named it.
    pub file: String,
    /// 1-based line of the offending value (or of the enclosing item).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is at fault: `wheel "caster"`, `wheel 3`, or `None` for the robot as a whole.
    pub subject: Option<String>,
    /// What is wrong and what would be right.
    pub message: String,
    /// The text of the offending line, for reports that quote it.
    pub source_line: String,
    /// Why the rule exists, where the message alone would be a paragraph: shown after
    /// the quoted line, as compilers show a note.
    pub note: Option<String>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: ", self.file)?;
        } else {
            write!(f, "{}:{}:{}: ", self.file, self.line, self.column)?;
        }
        if let Some(subject) = &self.subject {
            write!(f, "{subject}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl Diagnostic {
    /// A diagnostic at `line`, `column` (1-based; 0 for the file as a whole) of `text`,
    /// quoting that line.
    pub fn new(
        file: &str,
        text: &str,
        line: usize,
        column: usize,
        subject: Option<String>,
        message: String,
    ) -> Diagnostic {
        let source_line = text.lines().nth(line.saturating_sub(1)).unwrap_or("").to_string();
        Diagnostic {
            file: file.to_string(),
            line,
            column,
            subject,
            message,
            source_line,
            note: None,
        }
    }

    /// The diagnostic followed by the offending line and a caret under the column, as a
    /// compiler would show it.
    pub fn with_source(&self) -> String {
        let width = self.line.to_string().len();
        let pad = " ".repeat(width);
        let caret = " ".repeat(self.column.saturating_sub(1));
        let note = self.note.as_ref().map_or(String::new(), |n| format!("\n{pad} = note: {n}"));
        format!(
            "{self}\n{pad} |\n{line} | {src}\n{pad} | {caret}^{note}",
            line = self.line,
            src = self.source_line
        )
    }

    /// The same diagnostic with a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }
}

/// Every problem found in one file, in file order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Errors(pub Vec<Diagnostic>);

impl fmt::Display for Errors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{d}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Errors {}
