//! Opening an ISO-MME test (folder, `.mme`, `.chn`, `.zip`, or one channel
//! file) and reading its channels by code.
//!
//! Layout (ISO/TS 13499; docs/FORMATS.md, "ISO-MME in"): a test folder
//! holds `<test>.mme` and `Channel/` with the listing `<test>.chn` and one
//! file per channel, `<test>.001`, `<test>.002`, ... File and folder names
//! are matched ignoring case. A zip holds one such test, at its root or in a
//! folder of its own (as NHTSA's archives do): the one `.mme` member
//! anywhere in it names the test.
//!
//! What is read is capped, so that no file exhausts memory: a `.mme` or
//! `.chn` at [`MAX_HEADER_BYTES`]; a channel file at [`MAX_HEADER_BYTES`] plus
//! ([`Number of samples`] + [`SLACK_LINES`]) lines of [`SAMPLE_LINE_BYTES`]
//! (twice that for UTF-16), `Number of samples` itself at
//! [`MAX_SAMPLES`](super::channel::MAX_SAMPLES). A zip member is read
//! through the same cap, so a zip bomb stops at it.
//!
//! [`Number of samples`]: super::channel::ChannelFile::len

use super::channel::{parse_channel_file, ChannelFile, DeclaredTime, IsoChannel, MAX_SAMPLES};
use super::code::{check_pattern, matches_pattern};
use super::error::{IsoError, IsoParseError, TestError};
use super::header::{same_key, split_line, Header};
use super::text::{decode, lines, probe_encoding, probe_text, read_capped, read_more};
use crate::error::quote;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

/// Largest `.mme` or `.chn` file read, and the allowance for a channel
/// file's header: 4 MiB, a thousand times a real one.
pub const MAX_HEADER_BYTES: u64 = 4 << 20;

/// Bytes of a channel file looked at first, for `Number of samples`.
pub const PROBE_BYTES: u64 = 64 << 10;

/// Bytes allowed per sample line: `-1.2345678901234567E-300` with CRLF and
/// padding is under 40.
pub const SAMPLE_LINE_BYTES: u64 = 64;

/// Lines allowed beyond `Number of samples` (trailing blank lines).
pub const SLACK_LINES: u64 = 1024;

/// Where a test's files are.
enum Store {
    /// A folder on disk: the test root.
    Dir(PathBuf),
    /// A zip archive and the folder of the test inside it (`""` or
    /// `TEST/`).
    Zip {
        path: String,
        archive: zip::ZipArchive<BufReader<File>>,
        /// Member names as stored, and with `\` as `/` for matching.
        names: Vec<(String, String)>,
        prefix: String,
    },
}

impl Store {
    /// The display name of member `rel` (a path relative to the test root,
    /// with `/`), as found.
    fn display(&self, rel: &str) -> String {
        match self {
            Store::Dir(root) => root.join(rel).display().to_string(),
            Store::Zip { path, prefix, .. } => format!("{path}!{prefix}{rel}"),
        }
    }

    /// The actual relative name of `rel` matched ignoring case.
    fn find(&self, rel: &str) -> Option<String> {
        match self {
            Store::Dir(root) => {
                let mut dir = root.clone();
                let mut out = Vec::new();
                for part in rel.split('/') {
                    let found = std::fs::read_dir(&dir).ok()?.flatten().find_map(|e| {
                        let n = e.file_name().to_string_lossy().into_owned();
                        (n.to_lowercase() == part.to_lowercase()).then_some(n)
                    })?;
                    dir.push(&found);
                    out.push(found);
                }
                Some(out.join("/"))
            }
            Store::Zip { names, prefix, .. } => {
                // ASCII case only: it keeps byte lengths, so the prefix can
                // be cut off by its length.
                let want = format!("{prefix}{rel}");
                names
                    .iter()
                    .find(|(_, norm)| norm.eq_ignore_ascii_case(&want))
                    .and_then(|(_, norm)| norm.get(prefix.len()..))
                    .map(str::to_string)
            }
        }
    }

    /// Names of the files directly in folder `dir_rel` (`""` the root).
    fn list(&self, dir_rel: &str) -> Vec<String> {
        match self {
            Store::Dir(root) => std::fs::read_dir(root.join(dir_rel))
                .map(|it| {
                    it.flatten()
                        .filter(|e| e.path().is_file())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default(),
            Store::Zip { names, prefix, .. } => {
                let base = if dir_rel.is_empty() {
                    prefix.clone()
                } else {
                    format!("{prefix}{dir_rel}/")
                };
                names
                    .iter()
                    .filter_map(|(_, n)| n.strip_prefix(&base))
                    .filter(|rest| !rest.is_empty() && !rest.contains('/'))
                    .map(str::to_string)
                    .collect()
            }
        }
    }

    /// Opens member `rel` (as [`Store::find`] spells it) and hands its
    /// reader to `f`.
    fn with_reader<T>(
        &mut self,
        rel: &str,
        f: impl FnOnce(&mut dyn Read, &str) -> Result<T, IsoError>,
    ) -> Result<T, IsoError> {
        let name = self.display(rel);
        match self {
            Store::Dir(root) => {
                let file = File::open(root.join(rel)).map_err(|e| IsoError::io(&name, e))?;
                f(&mut BufReader::new(file), &name)
            }
            Store::Zip {
                archive,
                names,
                prefix,
                ..
            } => {
                let want = format!("{prefix}{rel}");
                let stored = names
                    .iter()
                    .find(|(_, n)| n.eq_ignore_ascii_case(&want))
                    .map(|(s, _)| s.clone())
                    .unwrap_or(want);
                let mut member = archive.by_name(&stored).map_err(|e| {
                    IsoError::test(
                        &name,
                        TestError::Member {
                            member: stored.clone(),
                            reason: e.to_string(),
                        },
                    )
                })?;
                f(&mut member, &name)
            }
        }
    }
}

/// One line of the `.chn` listing: `Name of channel 003 :CODE / text`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Listed {
    /// The channel number as written (`003`): the channel file's extension.
    pub number: String,
    /// The channel code (the first word of the value, up to a `/`).
    pub code: String,
    /// The free text after the `/` (may be empty).
    pub text: String,
    /// Line of the listing.
    pub line: u64,
}

impl Listed {
    /// Checks that a channel file's `Channel code` (`code`, in `header`,
    /// of the file called `name`) is the one this listing line gives.
    pub fn check_code(&self, header: &Header, code: &str, name: &str) -> Result<(), IsoError> {
        if code.eq_ignore_ascii_case(&self.code) {
            return Ok(());
        }
        let line = header.get("Channel code").map_or(1, |e| e.line);
        Err(IsoError::parse(
            name,
            line,
            IsoParseError::BadValue {
                key: "Channel code",
                expected: "the code the `.chn` listing gives this channel number",
                found: format!(
                    "{} (the listing, line {}, says {})",
                    quote(code),
                    self.line,
                    self.code
                ),
            },
        ))
    }
}

/// Where a channel file is ([`IsoTest::channel_source`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MemberSource {
    /// A file on disk.
    Path(PathBuf),
    /// The bytes of a zip member.
    Bytes(Vec<u8>),
}

/// An opened ISO-MME test.
pub struct IsoTest {
    store: Store,
    /// Display name of the test as given.
    display: String,
    name: String,
    mme: Option<Header>,
    chn: Header,
    chn_rel: String,
    listing: Vec<Listed>,
}

impl std::fmt::Debug for IsoTest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IsoTest")
            .field("display", &self.display)
            .field("name", &self.name)
            .field("channels", &self.listing.len())
            .finish()
    }
}

fn ext_is(path: &Path, ext: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// How a path names an ISO-MME test, told from what it is and its name
/// alone (what it holds is [`IsoTest::open`]'s to check): the test's
/// folder, its `.mme` or `.chn` file, or a `.zip` of it, the extension in
/// any case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TestPath {
    /// A folder (it should hold the `.mme`).
    Folder,
    /// The test's `.mme` file, in the test's folder.
    Mme,
    /// The channel listing `.chn`, in the test's `Channel` folder.
    Chn,
    /// A `.zip` of the test.
    Zip,
}

impl TestPath {
    /// How `p` names a test, or `None` when it names none (a channel file,
    /// a CSV, a path that is neither a folder nor one of the three files).
    pub fn of(p: &Path) -> Option<TestPath> {
        if p.is_dir() {
            Some(TestPath::Folder)
        } else if ext_is(p, "mme") {
            Some(TestPath::Mme)
        } else if ext_is(p, "chn") {
            Some(TestPath::Chn)
        } else if ext_is(p, "zip") {
            Some(TestPath::Zip)
        } else {
            None
        }
    }
}

/// Whether `p` names an ISO-MME test: a folder, or a `.mme`, `.chn` or
/// `.zip` file ([`TestPath::of`]).
pub fn is_test_path(p: &Path) -> bool {
    TestPath::of(p).is_some()
}

/// Whether `path` names a channel file: its extension is all digits
/// (`.001`).
pub fn is_channel_file_name(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| !e.is_empty() && e.bytes().all(|b| b.is_ascii_digit()))
}

fn stem(name: &str) -> String {
    Path::new(name)
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

fn read_header_file(store: &mut Store, rel: &str) -> Result<Header, IsoError> {
    store.with_reader(rel, |r, name| {
        let bytes = read_capped(
            r,
            name,
            MAX_HEADER_BYTES,
            "a `.mme` or `.chn` file may have",
        )?;
        let (text, _) = decode(&bytes, name)?;
        Header::parse(&text, name)
    })
}

/// `Number of samples` as the first look at a channel file's header finds
/// it.
fn announced_samples(text: &str) -> Option<u64> {
    for (_, l) in lines(text) {
        if l.trim().is_empty() {
            continue;
        }
        let (k, v) = split_line(l)?;
        if same_key(k, "Number of samples") {
            return v.parse().ok();
        }
    }
    None
}

/// Reads a channel file from `r` within the caps of the module notes.
pub fn read_channel_bytes(r: &mut dyn Read, name: &str) -> Result<Vec<u8>, IsoError> {
    let mut buf = Vec::new();
    r.take(PROBE_BYTES)
        .read_to_end(&mut buf)
        .map_err(|e| IsoError::io(name, e))?;
    let width = probe_encoding(&buf).width();
    let (limit, why) = match announced_samples(&probe_text(&buf)) {
        Some(n) => (
            MAX_HEADER_BYTES + (n.min(MAX_SAMPLES) + SLACK_LINES) * SAMPLE_LINE_BYTES * width,
            format!("a header and {n} samples (its `Number of samples`) may take"),
        ),
        None => (MAX_HEADER_BYTES, "a channel header may take".to_string()),
    };
    read_more(r, &mut buf, name, limit, &why)?;
    Ok(buf)
}

impl IsoTest {
    /// Opens the test `path` names: a test folder, its `.mme`, its `.chn`,
    /// a `.zip` of it, or one of its channel files (`Channel/TEST.001`).
    pub fn open(path: &Path) -> Result<IsoTest, IsoError> {
        let display = path.display().to_string();
        if !path.exists() {
            return Err(IsoError::io(
                &display,
                std::io::Error::from(std::io::ErrorKind::NotFound),
            ));
        }
        if path.is_dir() {
            let store = Store::Dir(path.to_path_buf());
            let mut mmes: Vec<String> = store
                .list("")
                .into_iter()
                .filter(|n| ext_is(Path::new(n), "mme"))
                .collect();
            mmes.sort();
            return match mmes.len() {
                0 => Err(IsoError::test(&display, TestError::NoMme)),
                1 => {
                    IsoTest::from_store(store, display, Some(mmes.remove(0)), None, None, "Channel")
                }
                _ => Err(IsoError::test(&display, TestError::ManyMme(mmes))),
            };
        }
        let parent = |p: &Path| match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let file_name = path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        if ext_is(path, "mme") {
            return IsoTest::from_store(
                Store::Dir(parent(path)),
                display,
                Some(file_name),
                None,
                None,
                "Channel",
            );
        }
        if ext_is(path, "chn") || is_channel_file_name(path) {
            let dir = parent(path);
            let root = parent(&dir);
            let dir_name = dir.file_name().map_or_else(
                || "Channel".to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let store = Store::Dir(root);
            let name = stem(&file_name);
            let mme = store.find(&format!("{name}.mme"));
            let chn = if ext_is(path, "chn") {
                Some(format!("{dir_name}/{file_name}"))
            } else {
                store.find(&format!("{dir_name}/{name}.chn"))
            };
            return IsoTest::from_store(store, display, mme, chn, Some(name), &dir_name);
        }
        if ext_is(path, "zip") {
            let f = File::open(path).map_err(|e| IsoError::io(&display, e))?;
            let archive = zip::ZipArchive::new(BufReader::new(f)).map_err(|e| IsoError::Zip {
                name: display.clone(),
                reason: e.to_string(),
            })?;
            let names: Vec<(String, String)> = archive
                .file_names()
                .filter(|n| !n.ends_with('/'))
                .map(|n| (n.to_string(), n.replace('\\', "/")))
                .collect();
            let mut mmes: Vec<String> = names
                .iter()
                .map(|(_, n)| n.clone())
                .filter(|n| ext_is(Path::new(n), "mme") && !n.starts_with("__MACOSX/"))
                .collect();
            mmes.sort();
            let mme = match mmes.len() {
                0 => return Err(IsoError::test(&display, TestError::NoMme)),
                1 => mmes.remove(0),
                _ => return Err(IsoError::test(&display, TestError::ManyMme(mmes))),
            };
            let (prefix, file) = match mme.rfind('/') {
                Some(i) => (mme[..=i].to_string(), mme[i + 1..].to_string()),
                None => (String::new(), mme.clone()),
            };
            let store = Store::Zip {
                path: display.clone(),
                archive,
                names,
                prefix,
            };
            return IsoTest::from_store(store, display, Some(file), None, None, "Channel");
        }
        Err(IsoError::test(&display, TestError::NotATest))
    }

    fn from_store(
        mut store: Store,
        display: String,
        mme_rel: Option<String>,
        chn_rel: Option<String>,
        name: Option<String>,
        chn_dir: &str,
    ) -> Result<IsoTest, IsoError> {
        let mme = match &mme_rel {
            Some(rel) => Some(read_header_file(&mut store, rel)?),
            None => None,
        };
        let name = name.unwrap_or_else(|| mme_rel.as_deref().map(stem).unwrap_or_default());
        let chn_rel = match chn_rel.or_else(|| store.find(&format!("{chn_dir}/{name}.chn"))) {
            Some(c) => c,
            None => {
                // One listing of another name is still the listing.
                let dir = store.find(chn_dir).unwrap_or_else(|| chn_dir.to_string());
                let chns: Vec<String> = store
                    .list(&dir)
                    .into_iter()
                    .filter(|n| ext_is(Path::new(n), "chn"))
                    .collect();
                match chns.as_slice() {
                    [one] => format!("{dir}/{one}"),
                    _ => return Err(IsoError::test(&display, TestError::NoChn { test: name })),
                }
            }
        };
        let chn = read_header_file(&mut store, &chn_rel)?;
        let listing = parse_listing(&chn, &store.display(&chn_rel))?;
        Ok(IsoTest {
            store,
            display,
            name,
            mme,
            chn,
            chn_rel,
            listing,
        })
    }

    /// The test name (the `.mme` file's stem): channel files are
    /// `Channel/<name>.NNN`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The test as given, for messages.
    pub fn display(&self) -> &str {
        &self.display
    }

    /// The `.mme` header, when the test has one.
    pub fn mme(&self) -> Option<&Header> {
        self.mme.as_ref()
    }

    /// The `.chn` header (its `Instrumentation standard` and the listing).
    pub fn chn(&self) -> &Header {
        &self.chn
    }

    /// The listed channels, in listing order.
    pub fn channels(&self) -> &[Listed] {
        &self.listing
    }

    /// The one listed channel whose code matches `pattern` (16 characters,
    /// `?` matching any), ignoring case.
    pub fn find(&self, pattern: &str) -> Result<&Listed, IsoError> {
        let hits: Vec<&Listed> = self
            .listing
            .iter()
            .filter(|l| matches_pattern(&l.code, pattern))
            .collect();
        match hits.as_slice() {
            [one] => Ok(one),
            [] => {
                let mut listing: Vec<&str> = self
                    .listing
                    .iter()
                    .take(20)
                    .map(|l| l.code.as_str())
                    .collect();
                if self.listing.len() > 20 {
                    listing.push("...");
                }
                Err(IsoError::test(
                    &self.display,
                    TestError::NoSuchCode {
                        code: pattern.to_string(),
                        listing: listing.join(", "),
                    },
                ))
            }
            many => Err(IsoError::test(
                &self.display,
                TestError::Ambiguous {
                    code: pattern.to_string(),
                    matches: many
                        .iter()
                        .map(|l| format!("{} ({})", l.code, l.number))
                        .collect::<Vec<_>>()
                        .join(", "),
                },
            )),
        }
    }

    /// Where the file of listed channel `number` is, for a reader that
    /// streams it: its path in a test folder, or its bytes (read within the
    /// caps of [`read_channel_bytes`]) in a zip. With its display name.
    pub fn channel_source(&mut self, number: &str) -> Result<(String, MemberSource), IsoError> {
        let rel = self.channel_rel(number)?;
        let name = self.store.display(&rel);
        match &self.store {
            Store::Dir(root) => Ok((name, MemberSource::Path(root.join(&rel)))),
            Store::Zip { .. } => {
                let bytes = self
                    .store
                    .with_reader(&rel, |r, name| read_channel_bytes(r, name))?;
                Ok((name, MemberSource::Bytes(bytes)))
            }
        }
    }

    /// The relative name of listed channel `number`'s file, as found.
    fn channel_rel(&self, number: &str) -> Result<String, IsoError> {
        let listed = self.listing.iter().find(|l| l.number == number);
        let dir = self
            .chn_rel
            .rsplit_once('/')
            .map_or(String::new(), |(d, _)| format!("{d}/"));
        self.store
            .find(&format!("{dir}{}.{number}", self.name))
            .ok_or_else(|| {
                IsoError::test(
                    &self.display,
                    TestError::NoChannelFile {
                        test: self.name.clone(),
                        number: number.to_string(),
                        code: listed.map_or_else(String::new, |l| l.code.clone()),
                    },
                )
            })
    }

    /// Reads and parses the file of listed channel `number` (`003`).
    pub fn read_file(&mut self, number: &str) -> Result<ChannelFile, IsoError> {
        let listed = self.listing.iter().find(|l| l.number == number).cloned();
        let rel = self.channel_rel(number)?;
        let file = self.store.with_reader(&rel, |r, name| {
            let bytes = read_channel_bytes(r, name)?;
            parse_channel_file(&bytes, name)
        })?;
        if let Some(l) = listed {
            l.check_code(&file.header, &file.code, &file.name)?;
        }
        Ok(file)
    }

    /// Reads the channel whose code matches `pattern`, with its time base
    /// (an explicit one looked up in this test).
    pub fn read_channel(&mut self, pattern: &str) -> Result<IsoChannel, IsoError> {
        let number = self.find(pattern)?.number.clone();
        let file = self.read_file(&number)?;
        self.resolve(file)
    }

    /// Gives `file` its time base: implicit as declared, explicit from the
    /// reference channel of this test.
    pub fn resolve(&mut self, file: ChannelFile) -> Result<IsoChannel, IsoError> {
        match &file.time {
            DeclaredTime::Explicit { reference } => {
                let number = self.find(reference)?.number.clone();
                let r = self.read_file(&number)?;
                file.with_reference(&r)
            }
            _ => file.into_implicit(),
        }
    }
}

/// The `Name of channel NNN` lines of a `.chn` header.
fn parse_listing(chn: &Header, name: &str) -> Result<Vec<Listed>, IsoError> {
    const PREFIX: &str = "name of channel";
    let mut out = Vec::new();
    for e in chn.entries() {
        let key = e
            .key
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_lowercase();
        let Some(number) = key.strip_prefix(PREFIX).map(str::trim) else {
            continue;
        };
        if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let (code, text) = match e.value.split_once('/') {
            Some((c, t)) => (c.trim(), t.trim()),
            None => (e.value.trim(), ""),
        };
        // The code is the first word (pyisomme reads it so too).
        let code = code.split_whitespace().next().unwrap_or("");
        if code.is_empty() || super::header::is_novalue(code) {
            return Err(IsoError::parse(
                name,
                e.line,
                IsoParseError::BadListing {
                    found: quote(&e.value),
                },
            ));
        }
        out.push(Listed {
            number: number.to_string(),
            code: code.to_string(),
            text: text.to_string(),
            line: e.line,
        });
    }
    if let Some(e) = chn.get("Number of channels") {
        if let Ok(n) = e.value.parse::<u64>() {
            if n != out.len() as u64 {
                return Err(IsoError::parse(
                    name,
                    e.line,
                    IsoParseError::ListingCount {
                        expected: n,
                        found: out.len() as u64,
                    },
                ));
            }
        }
    }
    Ok(out)
}

/// Reads one channel file given by its path, with its time base: an
/// implicit one from the file alone, an explicit one from the test the file
/// belongs to (its `Channel/` folder's listing).
pub fn read_channel_file(path: &Path) -> Result<IsoChannel, IsoError> {
    let name = path.display().to_string();
    let f = File::open(path).map_err(|e| IsoError::io(&name, e))?;
    let bytes = read_channel_bytes(&mut BufReader::new(f), &name)?;
    let file = parse_channel_file(&bytes, &name)?;
    match &file.time {
        DeclaredTime::Explicit { reference } => {
            // Look for the listing beside the file; without it the reference
            // cannot be found.
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let chn = Store::Dir(dir.clone())
                .list("")
                .into_iter()
                .find(|n| ext_is(Path::new(n), "chn"))
                .ok_or_else(|| {
                    IsoError::test(
                        &name,
                        TestError::ExplicitAlone {
                            reference: reference.clone(),
                        },
                    )
                })?;
            let mut test = IsoTest::open(&dir.join(chn))?;
            test.resolve(file)
        }
        _ => file.into_implicit(),
    }
}

/// A reference to one ISO-MME channel, as a tool's argument gives it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum IsoRef {
    /// A channel file (`TEST/Channel/TEST.003`).
    File(PathBuf),
    /// A test (folder, `.mme`, `.chn`, `.zip`) and a channel code or
    /// pattern (`TEST/TEST.mme:11HEAD0000H3ACXA`).
    Coded {
        /// The test.
        test: PathBuf,
        /// The code (16 characters, `?` for any).
        code: String,
    },
}

impl IsoRef {
    /// Parses `spec`: `PATH:CODE`, or a channel file's path.
    ///
    /// The rule for colons (a path may hold them, e.g. `C:\data`): the whole
    /// string is tried as a path first; only if nothing exists there is it
    /// split at its last colon, and then only when what follows is a
    /// 16-character code (letters, digits, `?`) and what precedes exists.
    /// `None` when `spec` is not an ISO-MME reference at all (no such path,
    /// or a path that is neither a channel file nor `PATH:CODE` of a test),
    /// so that a caller can try other readers.
    pub fn parse(spec: &str) -> Option<IsoRef> {
        let whole = Path::new(spec);
        if whole.is_file() && is_channel_file_name(whole) {
            return Some(IsoRef::File(whole.to_path_buf()));
        }
        if whole.exists() {
            return None;
        }
        let (path, code) = spec.rsplit_once(':')?;
        let code = check_pattern(code).ok()?;
        let p = Path::new(path);
        (p.exists() && is_test_path(p)).then(|| IsoRef::Coded {
            test: p.to_path_buf(),
            code,
        })
    }

    /// Reads the channel.
    pub fn read(&self) -> Result<IsoChannel, IsoError> {
        match self {
            IsoRef::File(p) => read_channel_file(p),
            IsoRef::Coded { test, code } => IsoTest::open(test)?.read_channel(code),
        }
    }
}

/// Reads the channel `spec` names (see [`IsoRef::parse`]); a spec that
/// names no ISO-MME channel is an [`IsoError::Spec`] saying why.
pub fn read_spec(spec: &str) -> Result<IsoChannel, IsoError> {
    match IsoRef::parse(spec) {
        Some(r) => r.read(),
        None => {
            let p = Path::new(spec);
            let reason = if p.exists() {
                "names a test or file, not one channel: add `:CODE` (a 16-character channel code) \
                 or give the channel file (`Channel/TEST.001`)"
            } else {
                "no such file, and not `PATH:CODE` with an existing test and a 16-character code"
            };
            Err(IsoError::Spec {
                spec: spec.to_string(),
                reason: reason.to_string(),
            })
        }
    }
}
