//! Writing nap's results as an ISO-MME test: a folder (or a zip of it) with
//! `<test>.mme`, `Channel/<test>.chn` and one channel file per signal.
//!
//! Every channel has the implicit time base (`Time of first sample`,
//! `Sampling interval`), its code, unit, dimension, direction and channel
//! frequency class. Numbers are written in shortest round-trip form
//! ([`crate::fmt_f64`], e.g. `0.1`, `-1.5e-7`, `386.089`): the same f64 reads
//! back, here and in pyisomme (Python's `float` and numpy read that form;
//! pyisomme itself writes pandas' `1.000000e-01`, 7 digits). Text is UTF-8
//! without a byte-order mark, lines end in `\n`, labels are padded to column
//! 29 as ISO-MME writers do.
//!
//! The `.mme` is the input test's, copied line for line (repeated labels,
//! order and values kept, re-encoded as UTF-8), with one line of nap's
//! appended: `Comments :<what nap did>` ([`mme_for_output`]); nothing of the
//! input's is overridden. Without an input test, nap writes
//! `Data format edition number :1.6`, `Laboratory test ref. number :<test>`
//! and `Title`, then the same comment.
//!
//! Nothing is left behind on failure: the folder is built in a temporary
//! folder beside the target and renamed into place (an existing target
//! folder is replaced only then); the zip is written to a temporary file
//! and renamed the same way.

use super::code::ChannelCode;
use super::error::{IsoError, TestError};
use super::header::{write_line, Header};
use crate::numbers::{fmt_f64, write_f64};
use crate::output::temporaries::register;
use crate::units::Unit;
use std::fs;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// The ISO-MME data format edition nap writes (ISO/TS 13499 RED A 1.6).
pub const EDITION: &str = "1.6";

/// One channel to write.
#[derive(Debug, Clone, PartialEq)]
pub struct OutChannel {
    /// Its code.
    pub code: ChannelCode,
    /// `Name of the channel` (free text; also in the `.chn` listing).
    pub name: String,
    /// The unit [`OutChannel::values`] are in (written as [`Unit::iso_name`];
    /// convert from the toolchain's with [`Unit::from_toolchain`]).
    pub unit: Unit,
    /// Time of sample 0, s.
    pub first: f64,
    /// Sampling interval, s.
    pub interval: f64,
    /// The samples.
    pub values: Vec<f64>,
    /// The CFC applied, if any (`Channel frequency class`).
    pub cfc: Option<u32>,
    /// Further header lines, written after nap's own (`Comments`, ...).
    pub extra: Vec<(String, String)>,
}

/// A test to write.
#[derive(Debug, Clone, PartialEq)]
pub struct OutTest {
    /// The test name: `<name>.mme`, `Channel/<name>.chn`, `<name>.001`.
    pub name: String,
    /// The `.mme` lines ([`mme_for_output`] makes them).
    pub mme: Header,
    /// `Instrumentation standard` of the `.chn` (the input's, if any).
    pub instrumentation: Option<String>,
    /// The channels, numbered 001, 002, ... in this order.
    pub channels: Vec<OutChannel>,
}

/// The `.mme` lines of an output test: `input`'s copied unchanged, or
/// nap's three lines when there is none, then `Comments :<comment>`.
pub fn mme_for_output(input: Option<&Header>, test: &str, comment: &str) -> Header {
    let mut h = match input {
        Some(h) => h.clone(),
        None => {
            let mut h = Header::new();
            h.push("Data format edition number", EDITION);
            h.push("Laboratory test ref. number", test);
            h.push(
                "Title",
                "Head kinematics from a nine-accelerometer package (nap)",
            );
            h
        }
    };
    h.push("Comments", comment);
    h
}

/// Writes one channel file.
pub fn write_channel(w: &mut impl Write, ch: &OutChannel) -> io::Result<()> {
    let code = ch.code;
    write_line(w, "Channel code", code.as_str())?;
    write_line(w, "Name of the channel", &ch.name)?;
    write_line(w, "Reference channel", "implicit")?;
    write_line(w, "Reference channel name", "NOVALUE")?;
    write_line(w, "Data source", "calculated")?;
    write_line(w, "Dimension", code.dimension())?;
    write_line(w, "Direction", &code.direction().to_string())?;
    let cfc = ch
        .cfc
        .map_or_else(|| "NOVALUE".to_string(), |c| c.to_string());
    write_line(w, "Channel frequency class", &cfc)?;
    write_line(w, "Unit", ch.unit.iso_name)?;
    write_line(w, "Time of first sample", &fmt_f64(ch.first))?;
    write_line(w, "Sampling interval", &fmt_f64(ch.interval))?;
    write_line(w, "Number of samples", &ch.values.len().to_string())?;
    for (k, v) in &ch.extra {
        write_line(w, k, v)?;
    }
    write_line(w, "Data status", "ok")?;
    for &v in &ch.values {
        write_f64(w, v)?;
        w.write_all(b"\n")?;
    }
    Ok(())
}

/// Writes the `.chn` listing.
pub fn write_chn(w: &mut impl Write, test: &OutTest) -> io::Result<()> {
    let std = test.instrumentation.as_deref().unwrap_or("NOVALUE");
    write_line(w, "Instrumentation standard", std)?;
    write_line(w, "Number of channels", &test.channels.len().to_string())?;
    for (i, ch) in test.channels.iter().enumerate() {
        let value = if ch.name.is_empty() {
            ch.code.to_string()
        } else {
            format!("{} / {}", ch.code, ch.name)
        };
        write_line(w, &format!("Name of channel {:03}", i + 1), &value)?;
    }
    Ok(())
}

/// Checks what would make a test that does not read back: a bad name, too
/// many or repeated channels, an empty channel, a number that is not
/// finite, an interval that is not positive.
fn check(test: &OutTest, target: &str) -> Result<(), IsoError> {
    let bad = |what: &'static str| IsoError::test(target, TestError::Target(what));
    let n = &test.name;
    if n.is_empty() || n == "." || n == ".." || n.contains(['/', '\\', ':', '\0']) {
        return Err(bad(
            "the test name must be a plain file name (no `/`, `\\` or `:`)",
        ));
    }
    if test.channels.len() > 999 {
        return Err(IsoError::test(
            target,
            TestError::TooManyChannels(test.channels.len()),
        ));
    }
    for (i, a) in test.channels.iter().enumerate() {
        if test.channels[..i].iter().any(|b| b.code == a.code) {
            return Err(IsoError::test(
                target,
                TestError::Ambiguous {
                    code: a.code.to_string(),
                    matches: "two channels to write".into(),
                },
            ));
        }
        if a.values.is_empty() {
            return Err(bad("a channel to write has no samples"));
        }
        if !(a.first.is_finite() && a.interval.is_finite() && a.interval > 0.0) {
            return Err(bad(
                "a channel's first time must be finite and its interval positive",
            ));
        }
        if let Some(k) = a.values.iter().position(|v| !v.is_finite()) {
            return Err(IsoError::Io {
                name: target.to_string(),
                error: crate::numbers::non_finite(
                    &format!("channel {} sample {k}", a.code),
                    a.values[k],
                ),
            });
        }
    }
    Ok(())
}

/// One file of the test.
enum Member<'a> {
    Mme,
    Chn,
    Channel(&'a OutChannel),
}

/// The files of the test, relative to its folder.
fn members(test: &OutTest) -> Vec<(String, Member<'_>)> {
    let n = &test.name;
    let mut out = vec![
        (format!("{n}.mme"), Member::Mme),
        (format!("Channel/{n}.chn"), Member::Chn),
    ];
    for (i, ch) in test.channels.iter().enumerate() {
        out.push((format!("Channel/{n}.{:03}", i + 1), Member::Channel(ch)));
    }
    out
}

fn write_member(w: &mut impl Write, test: &OutTest, m: &Member<'_>) -> io::Result<()> {
    match m {
        Member::Mme => test.mme.write(w),
        Member::Chn => write_chn(w, test),
        Member::Channel(ch) => write_channel(w, ch),
    }
}

fn parent_of(p: &Path) -> PathBuf {
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Largest `.mme` read to look for nap's mark.
const MAX_MME_BYTES: u64 = 1 << 20;

/// Whether an `.mme`'s text carries nap's mark: a `Comments` line whose
/// value begins `nap ` or `nap:`, the provenance nap's writers give it
/// (`nap napfld 0.1.0: corrected with ...`). An `.mme` that does not read
/// as a header is not nap's.
fn written_by_nap(text: &str, name: &str) -> bool {
    Header::parse(text, name).is_ok_and(|h| {
        h.get_all("Comments")
            .any(|v| v.starts_with("nap ") || v.starts_with("nap:"))
    })
}

/// The entries of `dir`, sorted by name, with their kinds.
fn entries(dir: &Path) -> io::Result<Vec<(String, fs::FileType)>> {
    let mut v = Vec::new();
    for e in fs::read_dir(dir)? {
        let e = e?;
        v.push((e.file_name().to_string_lossy().into_owned(), e.file_type()?));
    }
    v.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(v)
}

/// Why an existing folder may not be replaced by a test written there:
/// it holds anything but `*.mme` files and a `Channel/` folder of files
/// ([`TestError::NotATestFolder`]), or a test nap did not write
/// ([`TestError::NotWrittenByNap`]). `None`: it is empty, or an earlier
/// test of nap's.
fn why_kept(dir: &Path) -> io::Result<Option<TestError>> {
    let all = entries(dir)?;
    let mut mmes = Vec::new();
    for (name, kind) in &all {
        let is_mme = Path::new(name)
            .extension()
            .is_some_and(|x| x.eq_ignore_ascii_case("mme"));
        if kind.is_file() && is_mme {
            mmes.push(name.clone());
        } else if kind.is_dir() && name == "Channel" {
            if let Some((n, _)) = entries(&dir.join(name))?
                .into_iter()
                .find(|(_, k)| !k.is_file())
            {
                return Ok(Some(TestError::NotATestFolder {
                    entry: format!("Channel/{n}"),
                }));
            }
        } else {
            return Ok(Some(TestError::NotATestFolder {
                entry: name.clone(),
            }));
        }
    }
    if !all.is_empty() && mmes.is_empty() {
        return Ok(Some(TestError::NotWrittenByNap {
            what: "Channel/ without a .mme".into(),
        }));
    }
    for m in mmes {
        let mut text = Vec::new();
        fs::File::open(dir.join(&m))?
            .take(MAX_MME_BYTES)
            .read_to_end(&mut text)?;
        if !written_by_nap(&String::from_utf8_lossy(&text), &m) {
            return Ok(Some(TestError::NotWrittenByNap {
                what: format!("the test {m}"),
            }));
        }
    }
    Ok(None)
}

/// Whether [`write_test`] writes `path` as a zip (its name ends `.zip`).
fn is_zip(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("zip"))
}

/// What [`write_test`] would refuse before it writes anything: the test
/// (its name, its channels' codes and values) and the target (a folder it
/// may not replace, a file where a folder goes, a folder where a zip
/// goes). A caller that writes other outputs with the test checks first,
/// so that a refused test leaves none of them.
pub fn check_target(path: &Path, test: &OutTest) -> Result<(), IsoError> {
    if is_zip(path) {
        check_zip_target(path, test)
    } else {
        check_folder_target(path, test)
    }
}

fn check_folder_target(dir: &Path, test: &OutTest) -> Result<(), IsoError> {
    let target = dir.display().to_string();
    check(test, &target)?;
    if dir.exists() && !dir.is_dir() {
        return Err(IsoError::test(
            &target,
            TestError::Target("exists and is not a folder"),
        ));
    }
    if dir.is_dir() {
        if let Some(why) = why_kept(dir).map_err(|e| IsoError::io(&target, e))? {
            return Err(IsoError::test(&target, why));
        }
    }
    Ok(())
}

fn check_zip_target(path: &Path, test: &OutTest) -> Result<(), IsoError> {
    let target = path.display().to_string();
    check(test, &target)?;
    if path.is_dir() {
        return Err(IsoError::test(
            &target,
            TestError::Target("is a folder, not a file"),
        ));
    }
    Ok(())
}

/// Writes `test` as a folder at `dir` (which becomes the test folder,
/// holding `<name>.mme` and `Channel/`), replacing an existing folder there
/// only once the new one is complete, and only when that folder is empty or
/// holds a test nap wrote and nothing else (`*.mme` with nap's `Comments
/// :nap ...` line, `Channel/` of files; else [`TestError::NotATestFolder`]
/// or [`TestError::NotWrittenByNap`], and nothing is written): a
/// laboratory's own test, or a folder of other files, is never removed.
pub fn write_test_folder(dir: &Path, test: &OutTest) -> Result<(), IsoError> {
    let target = dir.display().to_string();
    check_folder_target(dir, test)?;
    let io = |e: io::Error| IsoError::io(&target, e);
    let parent = parent_of(dir);
    let mut b = tempfile::Builder::new();
    b.prefix(".nap-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // An ordinary folder (0777 less the umask), not a private 0700 one.
        b.permissions(fs::Permissions::from_mode(0o777));
    }
    let tmp = b.tempdir_in(&parent).map_err(io)?;
    // Each path of the folder being built is removed on a signal (the
    // handler unlinks the files, then removes the folders).
    let mut live = vec![register(tmp.path())];
    live.push(register(&tmp.path().join("Channel")));
    fs::create_dir(tmp.path().join("Channel")).map_err(io)?;
    for (rel, m) in members(test) {
        let path = tmp.path().join(&rel);
        live.push(register(&path));
        let mut w = BufWriter::new(fs::File::create(&path).map_err(io)?);
        write_member(&mut w, test, &m).map_err(io)?;
        w.flush().map_err(io)?;
    }
    // From here the new folder is ours to remove if the swap fails.
    let built = tmp.keep();
    let swapped = if dir.is_dir() {
        // Move the old folder aside, the new one in, then drop the old one;
        // if the second rename fails, put the old one back.
        tempfile::Builder::new()
            .prefix(".nap-old-")
            .tempdir_in(&parent)
            .and_then(|old| {
                let aside = old.path().join("old");
                fs::rename(dir, &aside)?;
                if let Err(e) = fs::rename(&built, dir) {
                    // Best effort: the error reported is the one that stopped us.
                    fs::rename(&aside, dir).ok();
                    return Err(e);
                }
                // `old`, with the previous test in it, is removed on drop.
                Ok(())
            })
    } else {
        fs::rename(&built, dir)
    };
    if let Err(e) = swapped {
        fs::remove_dir_all(&built).ok();
        return Err(io(e));
    }
    // In place: no longer temporary (the paths are the built folder's).
    for mut r in live {
        r.release();
    }
    Ok(())
}

/// Writes `test` as a zip at `path`, the test in a folder `<name>/` of its
/// own (as NHTSA's archives hold it), deflated; the file appears only once
/// complete.
pub fn write_test_zip(path: &Path, test: &OutTest) -> Result<(), IsoError> {
    let target = path.display().to_string();
    check_zip_target(path, test)?;
    let io = |e: io::Error| IsoError::io(&target, e);
    let zerr = |e: zip::result::ZipError| IsoError::Zip {
        name: target.clone(),
        reason: e.to_string(),
    };
    let mut b = tempfile::Builder::new();
    b.prefix(".nap-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(fs::Permissions::from_mode(0o666));
    }
    let tmp = b.tempfile_in(parent_of(path)).map_err(io)?;
    let mut live = register(tmp.path());
    let mut z = zip::ZipWriter::new(tmp);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (rel, m) in members(test) {
        z.start_file(format!("{}/{rel}", test.name), opts)
            .map_err(zerr)?;
        let mut w = BufWriter::new(&mut z);
        write_member(&mut w, test, &m).map_err(io)?;
        w.flush().map_err(io)?;
    }
    let tmp = z.finish().map_err(zerr)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    live.release();
    Ok(())
}

/// Writes `test` at `path`: a zip when `path` ends in `.zip`, else a
/// folder.
pub fn write_test(path: &Path, test: &OutTest) -> Result<(), IsoError> {
    if is_zip(path) {
        write_test_zip(path, test)
    } else {
        write_test_folder(path, test)
    }
}
