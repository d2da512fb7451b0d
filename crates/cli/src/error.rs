//! The CLI's error type: everything that is the user's input's fault (exit status 2).

use std::path::PathBuf;

/// An error caused by the command's input; printed on stderr, exit status 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The input is malformed or inconsistent; the message names the file and place.
    #[error("{0}")]
    Input(String),
}

impl CliError {
    /// An IO error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CliError::Io {
            path: path.into(),
            source,
        }
    }
}

/// Reads a whole file as text, with the path in the error; at most
/// `piano_collision::MAX_INPUT_BYTES` (256 MiB), so `/dev/zero` or a runaway file is an
/// error instead of unbounded memory.
pub fn read_text(path: &std::path::Path) -> Result<String, CliError> {
    piano_collision::read_input_text(path).map_err(|e| CliError::io(path, e))
}

/// Says where a picture or other output file went, as every subcommand does after
/// writing one: `WHAT written to PATH` on stdout, or nothing when stdout is one JSON
/// object (`--json`, whose caller named the file).
pub fn say_written(what: &str, path: &std::path::Path, json: bool) {
    if !json {
        println!("{what} written to {}", path.display());
    }
}

/// Writes a whole file, with the path in the error. Every picture, policy and JSON file
/// the CLI writes goes through here.
///
/// The text goes to a new temporary file in the same folder (created exclusively, so
/// nothing already there is followed or overwritten), which is then renamed onto `path`.
/// The rename replaces a symlink at `path` by the new file instead of writing through it
/// onto whatever it points to, and a reader never sees a half-written file.
pub fn write_text(path: &std::path::Path, text: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    write_with(path, |file| file.write_all(text.as_bytes()))
}

/// [`write_text`] for content written in pieces: `write` streams it into the temporary
/// file (so a large policy never sits in memory whole), which then replaces `path`.
pub fn write_with(
    path: &std::path::Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let name = path
        .file_name()
        .ok_or_else(|| CliError::Input(format!("{}: not a file name", path.display())))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".piano-{}.tmp", std::process::id()));
    let tmp = dir.join(tmp_name);
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(|e| CliError::io(path, e))?;
    if let Err(e) = write(&mut file) {
        let _ = std::fs::remove_file(&tmp);
        return Err(CliError::io(path, e));
    }
    drop(file);
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        CliError::io(path, e)
    })
}
