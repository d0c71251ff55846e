//! The files of a batch: what each test reads ([`inputs`], which
//! `--resume` also dates), checked before any test runs, so that no test
//! writes over what a test reads or what another output holds:
//!
//! * a test's own output may not be one of its inputs (the description,
//!   a channel file, a file of its ISO-MME test, the calibration file), nor
//!   an ISO-MME output folder hold one of them or the test's csv, nor an
//!   output lie inside the ISO-MME test folder it reads: that test fails,
//!   and the others run ([`own_conflict`]);
//! * across the batch, no output of one test may be, or hold, another
//!   test's input or output, the summary or the page, and no description
//!   may be given twice: the whole batch is refused and nothing is written
//!   ([`batch_conflict`]).
//!
//! Paths are compared by where they are, not by how they are named: after
//! symbolic links are followed and `.` and `..` resolved (a path that does
//! not exist yet, by its nearest existing folder and the names below it,
//! which are created as given), and an existing file also by its device
//! and inode (a hard link). A folder *holds* every path below it: an
//! ISO-MME output folder is replaced whole ([`nap_io::isomme::write_test`]).

use nap_io::description::{Calibration, ChannelRef, TestDescription};
use nap_io::isomme::TestPath;
use nap_io::output::{dev_ino, final_target};
use std::collections::HashMap;
use std::fs;
use std::path::{Component, Path, PathBuf};

/// Deepest folder level looked into for a test's input files: an ISO-MME
/// test folder is read from its top level (`.mme`) and `Channel/`.
const INPUT_DEPTH: usize = 2;

/// What a path is one of.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Role {
    /// A test's description.
    Description,
    /// A file a test reads.
    Input,
    /// A file or folder a test or the batch writes: the key or flag that
    /// names it (`outputs.csv`, `outputs.isomme`, `--summary`, `--html`).
    Output(&'static str),
}

/// One path of the batch.
#[derive(Debug, Clone)]
struct Item {
    /// The test it belongs to (`None`: the batch's own summary or page).
    test: Option<usize>,
    role: Role,
    /// As given.
    shown: String,
    /// Where it is.
    at: PathBuf,
    /// An existing regular file's device and inode.
    id: Option<(u64, u64)>,
    /// An existing folder (an ISO-MME test read from its folder).
    folder: bool,
}

impl Item {
    fn new(test: Option<usize>, role: Role, path: &Path) -> Item {
        let target = final_target(path).unwrap_or_else(|_| path.to_path_buf());
        let meta = fs::metadata(&target).ok();
        let id = meta.as_ref().filter(|m| m.is_file()).map(dev_ino);
        Item {
            test,
            role,
            shown: path.display().to_string(),
            at: located(&target),
            id,
            folder: meta.is_some_and(|m| m.is_dir()),
        }
    }

    /// Whether `self` (an output) lies inside `input`, a folder a test
    /// reads: writing it would add to that test.
    fn inside(&self, input: &Item) -> bool {
        input.folder
            && input.role == Role::Input
            && self.at != input.at
            && self.at.starts_with(&input.at)
    }

    /// Whether writing `self` would replace or remove `other`: the same
    /// file, or (`self` a folder) a path below it.
    fn covers(&self, other: &Item) -> bool {
        other.at.starts_with(&self.at) || (self.id.is_some() && self.id == other.id)
    }

    fn same(&self, other: &Item) -> bool {
        self.at == other.at || (self.id.is_some() && self.id == other.id)
    }
}

/// Where `path` is: canonical when it exists; else the canonical form of
/// its nearest existing ancestor with the remaining names appended (`..`
/// among them taken back lexically, as the folders that are not there yet
/// will be created by those names).
fn located(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        match std::env::current_dir() {
            Ok(d) => d.join(path),
            Err(_) => path.to_path_buf(),
        }
    };
    let parts: Vec<Component> = abs.components().collect();
    for k in (1..=parts.len()).rev() {
        let prefix: PathBuf = parts[..k].iter().collect();
        if let Ok(mut at) = fs::canonicalize(&prefix) {
            for c in &parts[k..] {
                match c {
                    Component::ParentDir => {
                        at.pop();
                    }
                    Component::Normal(n) => at.push(n),
                    _ => {}
                }
            }
            return at;
        }
    }
    abs
}

/// `path` and, when it is a folder, the files below it down to
/// [`INPUT_DEPTH`] levels (a link is listed, not followed).
fn with_contents(path: &Path, out: &mut Vec<PathBuf>) {
    out.push(path.to_path_buf());
    files_below(path, INPUT_DEPTH, out);
}

fn files_below(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if depth == 0 || !fs::metadata(dir).is_ok_and(|m| m.is_dir()) {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut below: Vec<(PathBuf, bool)> = entries
        .flatten()
        .map(|e| (e.path(), e.file_type().is_ok_and(|t| t.is_dir())))
        .collect();
    below.sort();
    for (p, is_dir) in below {
        if is_dir {
            files_below(&p, depth - 1, out);
        } else {
            out.push(p);
        }
    }
}

/// The files a test reads: the description, its channels' files (an
/// ISO-MME test whole), the calibration file.
pub fn inputs(path: &Path, d: &TestDescription) -> Vec<PathBuf> {
    let mut v = vec![path.to_path_buf()];
    for r in &d.channels.refs {
        let p = match r {
            ChannelRef::File(p) => p,
            ChannelRef::IsoMme { test, .. } => test,
            ChannelRef::Column { file, .. } => file,
        };
        // A test named by its .mme or .chn: its whole folder.
        let p = match TestPath::of(p) {
            Some(TestPath::Mme | TestPath::Chn) => p.parent().map_or(p.clone(), Path::to_path_buf),
            _ => p.clone(),
        };
        if !v.contains(&p) {
            v.push(p);
        }
    }
    v.push(match &d.package.calibration {
        Calibration::ErrorTerms { path, .. } => path.clone(),
        Calibration::Coefficients(p) => p.clone(),
    });
    v
}

/// The paths of one test: its description, what it reads, what it writes.
#[derive(Debug, Clone)]
pub struct TestFiles {
    items: Vec<Item>,
}

impl TestFiles {
    /// The test `index` of the batch, described at `path`: its inputs are
    /// those of [`inputs`] (an ISO-MME folder with the files in
    /// it), its outputs the description's csv and ISO-MME test.
    pub fn new(index: usize, path: &Path, d: &TestDescription) -> TestFiles {
        let mut items = vec![Item::new(Some(index), Role::Description, path)];
        for p in inputs(path, d).iter().skip(1) {
            let mut all = Vec::new();
            with_contents(p, &mut all);
            items.extend(all.iter().map(|q| Item::new(Some(index), Role::Input, q)));
        }
        let outs = [
            ("outputs.csv", &d.outputs.csv),
            ("outputs.isomme", &d.outputs.isomme),
        ];
        for (key, p) in outs {
            if let Some(p) = p {
                items.push(Item::new(Some(index), Role::Output(key), p));
            }
        }
        TestFiles { items }
    }

    /// A test whose description could not be read: its description only.
    pub fn unread(index: usize, path: &Path) -> TestFiles {
        TestFiles {
            items: vec![Item::new(Some(index), Role::Description, path)],
        }
    }

    /// The same paths, read only: its outputs are not written (the test
    /// fails before it runs).
    fn inputs_only(&self) -> TestFiles {
        TestFiles {
            items: self
                .items
                .iter()
                .filter(|i| !matches!(i.role, Role::Output(_)))
                .cloned()
                .collect(),
        }
    }
}

/// The text of a conflict: `out` would replace or remove `other`.
fn conflict(out: &Item, other: &Item, names: &[String], own: bool) -> String {
    let of = |i: &Item| match (own, i.test) {
        (false, Some(t)) => format!(" of {}", names[t]),
        _ => String::new(),
    };
    let what = |i: &Item| match &i.role {
        Role::Description => format!("the description {}", i.shown),
        Role::Input if own => format!("the test's input {}", i.shown),
        Role::Input => format!("the input {}{}", i.shown, of(i)),
        Role::Output(key) => format!("{key} {}{}", i.shown, of(i)),
    };
    let (o, x) = (what(out), what(other));
    let destroys = match other.role {
        Role::Description => "writing it would destroy the description",
        Role::Input => "writing it would destroy the input",
        Role::Output(_) => "one output would overwrite or remove the other",
    };
    if out.inside(other) {
        format!(
            "{o} lies inside {x}, a folder that is read: writing there would change the input \
             (choose another output)"
        )
    } else if out.same(other) {
        format!("{o} is also {x}: {destroys} (choose another output)")
    } else {
        format!("{o} is a folder that holds {x}: {destroys} (choose another output)")
    }
}

/// The first output of `t` that would replace or remove one of its own
/// inputs or its other output, as a message (the description's name is
/// the caller's to add).
pub fn own_conflict(t: &TestFiles) -> Option<String> {
    // What an output would destroy first, then what it would add to.
    let hits: [fn(&Item, &Item) -> bool; 2] = [Item::covers, Item::inside];
    for hit in hits {
        for (i, out) in t.items.iter().enumerate() {
            if !matches!(out.role, Role::Output(_)) {
                continue;
            }
            for (j, x) in t.items.iter().enumerate() {
                if i != j && hit(out, x) {
                    return Some(conflict(out, x, &[], true));
                }
            }
        }
    }
    None
}

/// The first conflict between tests, or between a test and the batch's
/// own outputs (`extra`: the flag and the file, e.g. `("--summary",
/// path)`): an output of one that would replace or remove a path of
/// another, or a description given twice. `names` are the descriptions as
/// given; `failed[i]`: test `i` does not run (its outputs are not
/// written, its inputs still count).
pub fn batch_conflict(
    tests: &[TestFiles],
    failed: &[bool],
    extra: &[(&'static str, &Path)],
    names: &[String],
) -> Option<String> {
    let mut items: Vec<Item> = Vec::new();
    for (t, f) in tests.iter().zip(failed) {
        let t = if *f { t.inputs_only() } else { t.clone() };
        items.extend(t.items);
    }
    items.extend(
        extra
            .iter()
            .map(|(flag, p)| Item::new(None, Role::Output(flag), p)),
    );
    // A description given twice.
    let descriptions: Vec<&Item> = items
        .iter()
        .filter(|i| i.role == Role::Description)
        .collect();
    for (k, a) in descriptions.iter().enumerate() {
        if let Some(b) = descriptions[..k].iter().find(|b| b.same(a)) {
            let given = if a.shown == b.shown {
                format!("the description {} is given twice", a.shown)
            } else {
                format!("the descriptions {} and {} are one file", b.shown, a.shown)
            };
            return Some(format!("{given}: each test runs once (give it once)"));
        }
    }
    let refused =
        |out: &Item, x: &Item| format!("{}; nothing was run", conflict(out, x, names, false));
    // Outputs by where they are, and existing ones by inode, so that each
    // path is looked up by its own place and its folders'.
    let mut at: HashMap<&Path, Vec<usize>> = HashMap::new();
    let mut ids: HashMap<(u64, u64), Vec<usize>> = HashMap::new();
    for (k, i) in items.iter().enumerate() {
        if matches!(i.role, Role::Output(_)) {
            at.entry(i.at.as_path()).or_default().push(k);
            if let Some(id) = i.id {
                ids.entry(id).or_default().push(k);
            }
        }
    }
    for (k, x) in items.iter().enumerate() {
        let by_place = x.at.ancestors().filter_map(|a| at.get(a)).flatten();
        let by_id = x.id.and_then(|id| ids.get(&id)).into_iter().flatten();
        for &o in by_place.chain(by_id) {
            let out = &items[o];
            // A test's own paths are [`own_conflict`]'s.
            let own = out.test.is_some() && out.test == x.test;
            if o != k && !own {
                return Some(refused(out, x));
            }
        }
    }
    // Then an output inside a folder another test reads (it would add
    // to that test, not destroy it).
    let folders: HashMap<&Path, usize> = items
        .iter()
        .enumerate()
        .filter(|(_, i)| i.folder && i.role == Role::Input)
        .map(|(k, i)| (i.at.as_path(), k))
        .collect();
    for out in items.iter().filter(|i| matches!(i.role, Role::Output(_))) {
        for a in out.at.ancestors().skip(1) {
            if let Some(&k) = folders.get(a) {
                let x = &items[k];
                if out.test.is_none() || out.test != x.test {
                    return Some(refused(out, x));
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn located_resolves_dots_links_and_names_not_there_yet() {
        let d = tempfile::tempdir().unwrap();
        let root = fs::canonicalize(d.path()).unwrap();
        fs::create_dir(root.join("a")).unwrap();
        fs::write(root.join("a/f"), "x").unwrap();
        assert_eq!(located(&root.join("a/./f")), root.join("a/f"));
        assert_eq!(located(&root.join("a/../a/f")), root.join("a/f"));
        // Not there yet: the folders below the last existing one are
        // created by name, so `..` among them goes back one name.
        assert_eq!(located(&root.join("a/new/../g")), root.join("a/g"));
        assert_eq!(located(&root.join("b/c/../../a/f")), root.join("a/f"));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(root.join("a"), root.join("link")).unwrap();
            assert_eq!(located(&root.join("link/f")), root.join("a/f"));
            assert_eq!(located(&root.join("link/new")), root.join("a/new"));
        }
    }

    #[test]
    fn a_folder_covers_what_is_below_it_and_a_file_itself() {
        let d = tempfile::tempdir().unwrap();
        let root = d.path();
        fs::create_dir_all(root.join("t/Channel")).unwrap();
        fs::write(root.join("t/Channel/T.001"), "x").unwrap();
        let folder = Item::new(Some(0), Role::Output("outputs.isomme"), &root.join("t"));
        let file = Item::new(Some(0), Role::Input, &root.join("t/Channel/T.001"));
        let beside = Item::new(Some(0), Role::Input, &root.join("tt"));
        assert!(folder.covers(&file));
        assert!(!file.covers(&folder));
        assert!(!folder.covers(&beside), "a name that only starts the same");
        #[cfg(unix)]
        {
            fs::hard_link(root.join("t/Channel/T.001"), root.join("hard")).unwrap();
            let hard = Item::new(Some(0), Role::Output("outputs.csv"), &root.join("hard"));
            assert!(hard.covers(&file) && hard.same(&file));
        }
    }

    #[test]
    fn contents_stop_at_the_depth_of_an_iso_mme_test() {
        let d = tempfile::tempdir().unwrap();
        let root = d.path();
        fs::create_dir_all(root.join("t/Channel/deeper")).unwrap();
        fs::write(root.join("t/T.mme"), "x").unwrap();
        fs::write(root.join("t/Channel/T.001"), "x").unwrap();
        fs::write(root.join("t/Channel/deeper/no"), "x").unwrap();
        let mut all = Vec::new();
        with_contents(&root.join("t"), &mut all);
        let rel: Vec<String> = all
            .iter()
            .map(|p| p.strip_prefix(root).unwrap().display().to_string())
            .collect();
        assert_eq!(rel, ["t", "t/Channel/T.001", "t/T.mme"]);
    }
}
