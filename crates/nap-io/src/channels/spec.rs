//! The channel-spec syntax: how a tool's argument (`--a0x SPEC`,
//! `--qdotx SPEC`) or a description's `{ spec = "..." }` names one channel.
//! This is the one parser of it; its user's page is `docs/FORMATS.md`,
//! "Channel specs".
//!
//! | spec                      | the channel                                                   |
//! |---------------------------|---------------------------------------------------------------|
//! | `FILE`                    | the file's one channel: ASCII, UDS-1992 or an ISO-MME channel file (`Channel/TEST.001`), told apart by its first bytes |
//! | `-`                       | the same, from stdin                                          |
//! | `TEST:CODE`               | the channel with ISO code CODE (16 characters, `?` any one) of an ISO-MME test: its folder, `.mme`, `.chn` or `.zip` |
//! | `FILE:NAME`, `FILE:#K`    | a column of a file with columns: of a delimited file with a header row (a logger's CSV) by its header or 1-based number; of a 7-column file by `t ax ay az wdotx wdoty wdotz` or number |
//! | `-:NAME`, `-:#K`          | the same, from stdin (several may share it)                   |
//!
//! A path may hold colons (`C:\data\a0x.txt`, `run:3/a0x.txt`), so the forms
//! are tried in this order and the first that fits wins:
//!
//! 1. the whole spec as a path: an existing file is `FILE`; an existing
//!    folder, `.mme`, `.chn` or `.zip` is an ISO-MME test, which holds many
//!    channels and is refused (add `:CODE`);
//! 2. `TEST:CODE`, split at the last colon, when what follows is a channel
//!    code and what precedes is an existing test;
//! 3. `FILE:NAME` or `FILE:#K`, split at each colon from the last to the
//!    first, the first whose left part is an existing file (or `-`)
//!    winning (so a column name may hold a colon too: `log.csv:a:x`).
//!
//! Which reader a `FILE` or `FILE:NAME` goes to is not in the spec but in
//! the file's first bytes ([`crate::detect()`]), as for every input.

use crate::delimited::{split_spec, ColumnRef};
use crate::isomme::{check_pattern, is_test_path, TestPath};
use std::fmt;
use std::path::{Path, PathBuf};

/// One channel, as a spec names it ([`parse_spec`]), its path resolved:
/// what a tool's `--a0x SPEC` and a test description's channel entry
/// become, and what [`super::open_ref`] opens.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ChannelRef {
    /// A channel file: ASCII, UDS-1992 (told apart by its first bytes) or
    /// an ISO-MME channel file (`Channel/TEST.001`).
    File(PathBuf),
    /// A channel of an ISO-MME test (folder, `.mme`, `.chn` or `.zip`) by
    /// its code or a pattern with `?` (`TEST/TEST.mme:11HEADCG00H3ACX?`).
    IsoMme {
        /// The test.
        test: PathBuf,
        /// The code or pattern (16 characters).
        code: String,
    },
    /// A column of a delimited file with a header row (`log.csv:AX`,
    /// `log.csv:#3`), read as [`super::ReadOptions::delimited`] says.
    Column {
        /// The file.
        file: PathBuf,
        /// The column.
        column: ColumnRef,
    },
}

impl ChannelRef {
    /// The spec string the toolchain's tools take for this channel:
    /// `FILE`, `TEST:CODE`, `FILE:NAME` or `FILE:#K`.
    pub fn spec(&self) -> String {
        match self {
            ChannelRef::File(p) => p.display().to_string(),
            ChannelRef::IsoMme { test, code } => format!("{}:{code}", test.display()),
            ChannelRef::Column { file, column } => column_spec(file, column),
        }
    }
}

/// A spec that names no channel.
#[derive(Debug)]
pub struct SpecError {
    /// The spec as given.
    pub spec: String,
    /// Why it names none.
    pub kind: SpecErrorKind,
}

/// Why a spec names no channel.
#[derive(Debug)]
pub enum SpecErrorKind {
    /// The empty string.
    Empty,
    /// An ISO-MME test without a code.
    NamesTest,
    /// A folder that is no ISO-MME test (it holds no `.mme` file).
    Directory,
    /// Nothing exists at the path, and no colon splits it into an existing
    /// test or file and a code or column. `path` is the whole spec as
    /// resolved; `error` what the operating system says of it.
    NoSuchFile {
        /// The path looked for.
        path: PathBuf,
        /// What opening it said (not found, permission, ...).
        error: std::io::Error,
        /// Whether the spec holds a colon (so a split was tried too).
        colon: bool,
    },
}

impl SpecError {
    /// Why the spec names nothing, in words that follow it: `names an
    /// ISO-MME test, not one channel: ...` (a test description prefixes
    /// its key and the quoted spec).
    pub fn reason(&self) -> String {
        match &self.kind {
            SpecErrorKind::Empty => "is empty: give a channel file, TEST:CODE or FILE:NAME".into(),
            SpecErrorKind::NamesTest => "names an ISO-MME test, not one channel: add :CODE (a \
                                         16-character channel code) or give the channel file \
                                         (Channel/TEST.001)"
                .into(),
            SpecErrorKind::Directory => "is a directory, not a file".into(),
            SpecErrorKind::NoSuchFile { path, .. } => format!(
                "names no channel: no such file {}, and no TEST:CODE or FILE:NAME with an \
                 existing test or file",
                path.display()
            ),
        }
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            // A plain path that is not there: what the system says, as for
            // any input the tools cannot open.
            SpecErrorKind::NoSuchFile {
                path,
                error,
                colon: false,
            } => write!(f, "cannot read {}: {error}", path.display()),
            SpecErrorKind::Directory => write!(f, "{}: is a directory, not a file", self.spec),
            _ => write!(f, "{}: {}", self.spec, self.reason()),
        }
    }
}

impl std::error::Error for SpecError {}

/// Whether folder `dir` holds a `.mme` file (so is an ISO-MME test).
fn holds_mme(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|it| {
        it.flatten().any(|e| {
            Path::new(&e.file_name())
                .extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("mme"))
        })
    })
}

/// Parses a channel spec (see the module docs). Relative paths are taken
/// relative to `base` when one is given (a test description's folder) and
/// come back joined to it; `-` (stdin) stays as it is.
pub fn parse_spec(spec: &str, base: Option<&Path>) -> Result<ChannelRef, SpecError> {
    let resolve = |p: &str| -> PathBuf {
        match base {
            Some(b) if p != "-" => b.join(p),
            _ => PathBuf::from(p),
        }
    };
    let fail = |kind| SpecError {
        spec: spec.to_string(),
        kind,
    };
    if spec.is_empty() {
        return Err(fail(SpecErrorKind::Empty));
    }
    if spec == "-" {
        return Ok(ChannelRef::File(PathBuf::from("-")));
    }
    // 1. The whole spec as a path.
    let whole = resolve(spec);
    if whole.is_dir() && !holds_mme(&whole) {
        return Err(fail(SpecErrorKind::Directory));
    }
    if whole.is_dir() || (whole.is_file() && is_test_path(&whole)) {
        return Err(fail(SpecErrorKind::NamesTest));
    }
    if whole.exists() {
        return Ok(ChannelRef::File(whole));
    }
    // 2. TEST:CODE at the last colon.
    if let Some((left, code)) = spec.rsplit_once(':') {
        if let Ok(code) = check_pattern(code) {
            let test = resolve(left);
            if test.exists() && is_test_path(&test) {
                return Ok(ChannelRef::IsoMme { test, code });
            }
        }
    }
    // 3. FILE:NAME or FILE:#K at the colon whose left part is a file.
    let is_file = |p: &str| p == "-" || resolve(p).is_file();
    if let Some((file, column)) = split_spec(spec, is_file) {
        return Ok(ChannelRef::Column {
            file: resolve(file),
            column,
        });
    }
    let error = std::fs::metadata(&whole)
        .err()
        .unwrap_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound));
    Err(fail(SpecErrorKind::NoSuchFile {
        path: whole,
        error,
        colon: spec.contains(':'),
    }))
}

/// The spec string of a column reference, for messages: `FILE:NAME`,
/// `FILE:#K`.
pub fn column_spec(file: &Path, column: &ColumnRef) -> String {
    match column {
        ColumnRef::Name(n) => format!("{}:{n}", file.display()),
        ColumnRef::Index(k) => format!("{}:#{k}", file.display()),
    }
}

/// The files a channel spec reads, found without reading any of them: for
/// the check that no output of the run is one of its inputs
/// (`crate::output::RunFiles`). `FILE` and a column's file are themselves
/// (`-`, stdin, stays `-`); an ISO-MME test is its `.zip`, or its `.mme`
/// or `.chn` and every file of its folder and of the folder's `Channel`
/// folder (the channel file the code picks is one of them). A spec that
/// does not parse names none: opening it gives the error.
pub fn spec_files(spec: &str) -> Vec<PathBuf> {
    match parse_spec(spec, None) {
        Ok(ChannelRef::File(p)) | Ok(ChannelRef::Column { file: p, .. }) => vec![p],
        Ok(ChannelRef::IsoMme { test, .. }) => test_files(&test),
        Err(_) => Vec::new(),
    }
}

/// The files of the ISO-MME test `test` (see [`spec_files`]).
fn test_files(test: &Path) -> Vec<PathBuf> {
    let parent = |p: &Path| match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let folder = match TestPath::of(test) {
        Some(TestPath::Folder) => test.to_path_buf(),
        Some(TestPath::Mme) => parent(test),
        Some(TestPath::Chn) => parent(&parent(test)),
        // A zip: one file.
        Some(TestPath::Zip) | None => return vec![test.to_path_buf()],
    };
    let mut files = vec![test.to_path_buf()];
    let Ok(entries) = std::fs::read_dir(&folder) else {
        return files;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_file() {
            files.push(p);
        } else if p.is_dir() && e.file_name().eq_ignore_ascii_case("channel") {
            if let Ok(inner) = std::fs::read_dir(&p) {
                files.extend(inner.flatten().map(|e| e.path()).filter(|p| p.is_file()));
            }
        }
    }
    files
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn the_files_a_spec_reads() {
        let d = tempfile::tempdir().unwrap();
        let p = |n: &str| d.path().join(n);
        let s = |n: &str| p(n).to_string_lossy().into_owned();
        fs::create_dir_all(p("T/Channel")).unwrap();
        for f in ["T/T.mme", "T/Channel/T.chn", "T/Channel/T.001", "log.csv"] {
            fs::write(p(f), "x\n").unwrap();
        }
        fs::write(p("T.zip"), b"PK").unwrap();
        let code = "11HEADCG00H3ACX0";
        let mut all = vec![p("T/T.mme"), p("T/Channel/T.chn"), p("T/Channel/T.001")];
        all.sort();
        for test in ["T", "T/T.mme", "T/Channel/T.chn"] {
            let mut got = spec_files(&format!("{}:{code}", s(test)));
            assert_eq!(got.first(), Some(&p(test)), "{test}");
            got.retain(|f| f != &p("T"));
            got.sort();
            got.dedup();
            assert_eq!(got, all, "{test}");
        }
        assert_eq!(
            spec_files(&format!("{}:{code}", s("T.zip"))),
            vec![p("T.zip")]
        );
        assert_eq!(
            spec_files(&format!("{}:ax", s("log.csv"))),
            vec![p("log.csv")]
        );
        assert_eq!(
            spec_files(&s("T/Channel/T.001")),
            vec![p("T/Channel/T.001")]
        );
        assert_eq!(spec_files("-"), vec![PathBuf::from("-")]);
        assert!(spec_files(&s("missing.txt")).is_empty());
    }

    #[test]
    fn each_form_in_its_order() {
        let d = tempfile::tempdir().unwrap();
        let p = |n: &str| d.path().join(n).to_string_lossy().into_owned();
        fs::write(p("a0x.txt"), "1\n").unwrap();
        fs::write(p("log.csv"), "t,ax\n0,1\n").unwrap();
        fs::write(p("odd:name.txt"), "1\n").unwrap();
        fs::create_dir_all(d.path().join("T/Channel")).unwrap();
        fs::write(p("T/T.mme"), "Data format edition number :1.6\n").unwrap();
        fs::write(p("T.zip"), b"PK").unwrap();
        let code = "11HEADCG00H3ACX0";

        assert_eq!(
            parse_spec(&p("a0x.txt"), None).unwrap(),
            ChannelRef::File(p("a0x.txt").into())
        );
        assert_eq!(parse_spec("-", None).unwrap(), ChannelRef::File("-".into()));
        // A colon in a file's name: the whole spec is a path first.
        assert_eq!(
            parse_spec(&p("odd:name.txt"), None).unwrap(),
            ChannelRef::File(p("odd:name.txt").into())
        );
        fs::create_dir(d.path().join("empty")).unwrap();
        let e = parse_spec(&p("empty"), None).unwrap_err();
        assert!(matches!(e.kind, SpecErrorKind::Directory));
        assert!(e.to_string().ends_with("empty: is a directory, not a file"));
        for test in ["T", "T/T.mme", "T.zip"] {
            assert_eq!(
                parse_spec(&format!("{}:{code}", p(test)), None).unwrap(),
                ChannelRef::IsoMme {
                    test: p(test).into(),
                    code: code.into()
                },
                "{test}"
            );
            let e = parse_spec(&p(test), None).unwrap_err();
            assert!(matches!(e.kind, SpecErrorKind::NamesTest), "{test}");
            assert!(e.to_string().ends_with(
                "names an ISO-MME test, not one channel: add :CODE (a 16-character channel \
                 code) or give the channel file (Channel/TEST.001)"
            ));
        }
        // Patterns with `?`, in any case.
        assert_eq!(
            parse_spec(&format!("{}:11headcg00h3acx?", p("T")), None).unwrap(),
            ChannelRef::IsoMme {
                test: p("T").into(),
                code: "11HEADCG00H3ACX?".into()
            }
        );
        assert_eq!(
            parse_spec(&format!("{}:ax", p("log.csv")), None).unwrap(),
            ChannelRef::Column {
                file: p("log.csv").into(),
                column: ColumnRef::Name("ax".into())
            }
        );
        assert_eq!(
            parse_spec(&format!("{}:#2", p("log.csv")), None).unwrap(),
            ChannelRef::Column {
                file: p("log.csv").into(),
                column: ColumnRef::Index(2)
            }
        );
        // A column name with a colon.
        assert_eq!(
            parse_spec(&format!("{}:a:x", p("log.csv")), None).unwrap(),
            ChannelRef::Column {
                file: p("log.csv").into(),
                column: ColumnRef::Name("a:x".into())
            }
        );
        assert_eq!(
            parse_spec("-:ay", None).unwrap(),
            ChannelRef::Column {
                file: "-".into(),
                column: ColumnRef::Name("ay".into())
            }
        );
        // A code after a file that is not a test is a column name.
        assert_eq!(
            parse_spec(&format!("{}:{code}", p("log.csv")), None).unwrap(),
            ChannelRef::Column {
                file: p("log.csv").into(),
                column: ColumnRef::Name(code.into())
            }
        );
    }

    #[test]
    fn what_names_nothing_says_why() {
        let d = tempfile::tempdir().unwrap();
        let missing = d.path().join("nope.txt");
        let e = parse_spec(missing.to_str().unwrap(), None).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "cannot read {}: No such file or directory (os error 2)",
                missing.display()
            )
        );
        let e = parse_spec("nope.csv:ax", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "nope.csv:ax: names no channel: no such file nope.csv:ax, and no TEST:CODE or \
             FILE:NAME with an existing test or file"
        );
        let e = parse_spec("", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            ": is empty: give a channel file, TEST:CODE or FILE:NAME"
        );
    }

    #[test]
    fn a_base_resolves_relative_paths() {
        let d = tempfile::tempdir().unwrap();
        fs::write(d.path().join("a.txt"), "1\n").unwrap();
        assert_eq!(
            parse_spec("a.txt", Some(d.path())).unwrap(),
            ChannelRef::File(d.path().join("a.txt"))
        );
        assert_eq!(
            parse_spec("a.txt:#1", Some(d.path())).unwrap(),
            ChannelRef::Column {
                file: d.path().join("a.txt"),
                column: ColumnRef::Index(1)
            }
        );
        let abs = d.path().join("a.txt");
        assert_eq!(
            parse_spec(abs.to_str().unwrap(), Some(Path::new("/elsewhere"))).unwrap(),
            ChannelRef::File(abs)
        );
    }
}
