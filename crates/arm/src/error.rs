//! The crate's one error type.

/// Everything that can go wrong while reading a robot, a sphere model, an SRDF or a
/// problem file, or while putting them together. Each variant names the file and, where
/// there is one, the line, element and attribute or JSON field at fault.
#[derive(Debug, thiserror::Error)]
pub enum ArmError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("{file}: not well-formed XML: {source}")]
    Xml {
        /// The file.
        file: String,
        /// The parser's error (it carries the line and column).
        source: roxmltree::Error,
    },
    /// The root element is not `<robot>`.
    #[error("{file}:{line}: the root element is <{found}>, expected <robot>")]
    NotARobot {
        /// The file.
        file: String,
        /// The line of the root element.
        line: u32,
        /// The root element's name.
        found: String,
    },
    /// A required attribute or child element is missing.
    #[error("{file}:{line}: <{element}> has no {what}")]
    Missing {
        /// The file.
        file: String,
        /// The line of the element.
        line: u32,
        /// The element that lacks it.
        element: String,
        /// What is missing (`attribute "name"`, `<limit>` …).
        what: String,
    },
    /// An attribute's value is not what it must be.
    #[error("{file}:{line}: <{element} {attribute}=\"{value}\">: {expected}")]
    BadValue {
        /// The file.
        file: String,
        /// The line of the element.
        line: u32,
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value found.
        value: String,
        /// What was expected instead.
        expected: &'static str,
    },
    /// A joint type piano-arm does not model.
    #[error(
        "{file}:{line}: joint \"{joint}\" has type \"{kind}\"; supported: revolute, continuous, prismatic, fixed"
    )]
    UnsupportedJoint {
        /// The file.
        file: String,
        /// The line of the joint.
        line: u32,
        /// The joint's name.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A name (link or joint) that is referenced but never defined, or defined twice.
    #[error("{file}:{line}: {problem}")]
    Structure {
        /// The file.
        file: String,
        /// The line of the offending element.
        line: u32,
        /// What is wrong (`joint "j2" names parent link "l9", which does not exist` …).
        problem: String,
    },
    /// The links do not form one tree (no root, several roots, or a cycle).
    #[error("{file}: the links do not form one tree: {problem}")]
    NotATree {
        /// The file.
        file: String,
        /// What is wrong.
        problem: String,
    },
    /// A collision element of a sphere model is not a sphere.
    #[error(
        "{file}:{line}: link \"{link}\" has <{geometry}> collision geometry; a sphere model may hold only <sphere>"
    )]
    NotASphere {
        /// The file.
        file: String,
        /// The line of the geometry element.
        line: u32,
        /// The link.
        link: String,
        /// The geometry found.
        geometry: String,
    },
    /// The sphere model or SRDF names a link the robot does not have.
    #[error("{file}: link \"{link}\" is not a link of robot \"{robot}\"")]
    UnknownLink {
        /// The file that names it.
        file: String,
        /// The link.
        link: String,
        /// The robot.
        robot: String,
    },
    /// A joint named to be locked, or in a problem file, is not a movable joint.
    #[error("joint \"{joint}\" is not a movable joint of robot \"{robot}\"")]
    UnknownJoint {
        /// The joint.
        joint: String,
        /// The robot.
        robot: String,
    },
    /// The checker's state type has another number of joints than the robot.
    #[error("robot \"{robot}\" has {found} movable joints, the state type has {expected}")]
    DofMismatch {
        /// The robot.
        robot: String,
        /// Joints in the state type.
        expected: usize,
        /// Joints of the robot.
        found: usize,
    },
    /// A joint's limits cannot bound a joint space (too large for piano-cspace).
    #[error(
        "robot \"{robot}\": joint \"{joint}\" has limits [{lower}, {upper}], which piano-cspace cannot use as bounds"
    )]
    BadLimits {
        /// The robot.
        robot: String,
        /// The joint.
        joint: String,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// A problem file is not valid JSON or does not follow the schema.
    #[error("{file}:{line}: field `{path}`: {message}")]
    Json {
        /// The file.
        file: String,
        /// The line (1-based) where the JSON parser stopped.
        line: usize,
        /// The JSON path of the field at fault (`problems[3].obstacles[0].radius`).
        path: String,
        /// The JSON parser's message.
        message: String,
    },
    /// A path given to be drawn is empty or has a configuration that does not fit the
    /// robot.
    #[error("path to draw: {problem}")]
    BadPath {
        /// What is wrong (`configuration 3 has 6 values, robot "panda" has 7 …`).
        problem: String,
    },
    /// A drawing option is outside its allowed range.
    #[error("draw option `{option}`: {expected}")]
    BadOption {
        /// The option (a field of `DrawOptions`).
        option: String,
        /// What is allowed.
        expected: String,
    },
    /// Something this machine cannot do (a SIMD level its CPU lacks).
    #[error("{what} is not supported on this CPU")]
    Unsupported {
        /// What was asked for.
        what: String,
    },
    /// A problem file's field has a value outside its allowed range.
    #[error("{file}{}: field `{field}`: {expected}", at_line(*.line))]
    BadField {
        /// The file.
        file: String,
        /// The line (1-based) where the field's value starts, when known (the checker's
        /// own parameters have none).
        line: Option<usize>,
        /// The JSON path of the field.
        field: String,
        /// What is allowed.
        expected: String,
    },
}

/// `:line` for a known line, nothing otherwise.
fn at_line(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
}

impl ArmError {
    /// The error with the line of its JSON field filled in from the file's text, for a
    /// [`ArmError::BadField`] that has none (other errors are returned unchanged).
    pub fn located_in(self, text: &str) -> ArmError {
        match self {
            ArmError::BadField {
                file,
                line: None,
                field,
                expected,
            } => {
                let line = crate::jsonpos::line_of(text, &field);
                ArmError::BadField {
                    file,
                    line,
                    field,
                    expected,
                }
            }
            other => other,
        }
    }
}
