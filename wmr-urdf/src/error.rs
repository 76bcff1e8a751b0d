//! Errors of the import and of the exports, each naming where the problem is.

use std::fmt;

/// Why a URDF could not be imported: the file, the line and column of the offending
/// element or attribute (0 when the problem belongs to the robot as a whole), the joint
/// or link at fault, what is wrong and what would be right.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ImportError {
    /// The file as the caller named it.
    pub file: String,
    /// 1-based line, or 0.
    pub line: u32,
    /// 1-based column, or 0.
    pub column: u32,
    /// What is at fault, e.g. `joint "left_wheel_joint"` or `link "base"`.
    pub subject: Option<String>,
    /// What is wrong and what would be right.
    pub message: String,
}

impl fmt::Display for ImportError {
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

impl std::error::Error for ImportError {}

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
