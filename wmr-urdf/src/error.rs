//! Errors of the import and of the exports, each naming where the problem is.

use std::fmt;

/// Why a URDF could not be imported: a diagnostic like a description's (the file, the
/// line and column of the offending element or attribute, 0 when the problem belongs to
/// the robot as a whole, the joint or link at fault, what is wrong and what would be
/// right, and the quoted line), boxed because it travels up through every parsing step.
pub type ImportError = Box<wmr_model::Diagnostic>;

/// An [`ImportError`] at `line`:`column` of `file` (`text` is the source, to quote the line).
pub(crate) fn diagnostic(
    file: &str,
    text: &str,
    line: usize,
    column: usize,
    subject: Option<String>,
    message: String,
) -> ImportError {
    Box::new(wmr_model::Diagnostic::new(file, text, line, column, subject, message))
}

/// Why a parameter file could not be written for a robot: its description file, and
/// what the target (nav2, a ros2_controllers controller) cannot express.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportError {
    /// The description file the model was read from.
    pub file: String,
    /// The wheel at fault, where one is.
    pub wheel: Option<String>,
    /// What is wrong and what would be right.
    pub message: String,
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.file)?;
        if let Some(w) = &self.wheel {
            write!(f, "wheel \"{w}\": ")?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExportError {}
