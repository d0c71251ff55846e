//! `index.html` in a real browser (scripts/html-check.sh): headless
//! Chromium loads the page, takes a screenshot, and dumps the DOM after the
//! scripts ran.
//!
//! Passes when
//! - the screenshot is not blank: a fair share of non-white pixels, and the
//!   curves' colours among them (the inline SVG was drawn);
//! - the page logged nothing on the console (Chromium's
//!   `--enable-logging=stderr` prints every console message, errors
//!   included, as a `CONSOLE` line) and its error trap recorded no script
//!   error in the DOM;
//! - the sorting script ran: `#sort=-hic15` in the address leaves the rows
//!   in descending HIC15 order, checked against an order computed here.
//!
//! A page with a deliberate script error must fail the same checks, so the
//! checks are known to be able to fail.
//!
//! Needs Chromium, so it is ignored by default: `scripts/html-check.sh`
//! installs Chromium if missing and runs it (`NAP_CHROMIUM` names the
//! executable; `NAP_HTML_CHECK_DIR` keeps the page and the screenshot).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use nap_plot::{html_index, six_panel_svg, Summary, TestSection, TestTraces, X_COLOR};
use resvg::tiny_skia::Pixmap;

/// Flags that let Chromium run headless as root on a machine without a
/// network or a GPU (.library/env/machines/rust.md): no sandbox, no GPU, and
/// none of its background connections.
const FLAGS: [&str; 10] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--enable-logging=stderr",
];

/// Viewport of the screenshot: the table and the first test page.
const WINDOW: (u32, u32) = (1400, 2000);

/// Longest a Chromium run may take before the test gives up on it.
const TIMEOUT: Duration = Duration::from_secs(120);

/// Share of the screenshot that must be other than white: the table and a
/// six-panel page cover far more; a page that failed to render, or rendered
/// only its heading, covers less.
const MIN_INK: f64 = 0.04;

/// Pixels in the curves' x colour that must be seen: a few hundred per
/// panel with an x curve.
const MIN_CURVE_PIXELS: usize = 500;

fn chromium() -> String {
    std::env::var("NAP_CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".to_string())
}

/// Runs Chromium on `url` with `extra` flags and a fresh profile in `dir`;
/// returns (stdout, stderr).
fn run(dir: &Path, name: &str, extra: &[String], url: &str) -> (String, String) {
    let profile = dir.join(format!("profile-{name}"));
    let mut cmd = Command::new(chromium());
    cmd.args(FLAGS)
        .arg("--v=0")
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap_or_else(|e| {
        panic!(
            "cannot start {}: {e} (scripts/html-check.sh installs it)",
            chromium()
        )
    });
    let start = Instant::now();
    // Read the pipes on threads so a chatty Chromium cannot block on a full
    // pipe while we wait.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out, &mut s).ok();
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err, &mut s).ok();
        s
    });
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "chromium {name} exited with {status}");
            break;
        }
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            panic!("chromium {name} took more than {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (t_out.join().unwrap(), t_err.join().unwrap())
}

/// What is wrong with a page, from its DOM after load and Chromium's log.
fn page_problems(dom: &str, log: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in log.lines().filter(|l| l.contains(":CONSOLE")) {
        out.push(format!("console: {line}"));
    }
    if let Some(i) = dom.find("data-js-error=\"") {
        let rest = &dom[i + 15..];
        out.push(format!(
            "script error: {}",
            &rest[..rest.find('"').unwrap_or(rest.len())]
        ));
    }
    if !dom.contains("data-sort-ready=\"1\"") {
        out.push("the sorting script did not finish".to_string());
    }
    out
}

fn half_sine(t: &[f64], t0: f64, width: f64, peak: f64) -> Vec<f64> {
    t.iter()
        .map(|&x| {
            if (t0..=t0 + width).contains(&x) {
                peak * (std::f64::consts::PI * (x - t0) / width).sin()
            } else {
                0.0
            }
        })
        .collect()
}

fn summary(record: &str, hic15: f64) -> Summary {
    Summary {
        record: record.to_string(),
        hic15,
        hic15_t1: 0.025,
        hic15_t2: 0.035,
        hic36: hic15 * 1.1,
        hic36_t1: 0.022,
        hic36_t2: 0.038,
        a_peak_g: 91.65,
        a_peak_t: 0.03,
        a3ms_g: 85.0,
        wdot_peak: 3741.7,
        wdot_peak_t: 0.03,
        w_peak: 37.4,
        w_peak_t: 0.03,
        wx_peak: 30.0,
        wy_peak: 20.0,
        wz_peak: 10.0,
        bric: f64::NAN,
        damage: 0.2,
    }
}

/// A series of three tests, HIC15 not in record order.
fn series() -> (Vec<TestSection>, Vec<(String, f64)>) {
    let t: Vec<f64> = (0..1001).map(|i| f64::from(i) * 1e-4).collect();
    let records = [("T1 <a&b>", 400.0), ("T2", 900.5), ("T3", 120.25)];
    let mut out = Vec::new();
    for (k, (name, hic)) in records.iter().enumerate() {
        let s = 1.0 + 0.2 * k as f64;
        let hs = |p: f64| half_sine(&t, 0.02, 0.02, p * s);
        let lin = [hs(80.0), hs(40.0), hs(20.0)];
        let acc = [hs(3000.0), hs(-2000.0), hs(1000.0)];
        let vel = [hs(30.0), hs(20.0), hs(-10.0)];
        let traces = TestTraces {
            title: name,
            times: &t,
            linear_g: [&lin[0], &lin[1], &lin[2]],
            angular_acc: [&acc[0], &acc[1], &acc[2]],
            angular_vel: [&vel[0], &vel[1], &vel[2]],
        };
        let sm = summary(name, *hic);
        out.push(TestSection {
            name: name.to_string(),
            page: six_panel_svg(&traces, Some(&sm)).unwrap(),
            summary: Some(sm),
        });
    }
    (
        out,
        records.iter().map(|(n, h)| (n.to_string(), *h)).collect(),
    )
}

fn work_dir() -> (PathBuf, Option<tempfile::TempDir>) {
    match std::env::var_os("NAP_HTML_CHECK_DIR") {
        Some(d) => {
            let d = PathBuf::from(d);
            std::fs::create_dir_all(&d).unwrap();
            (std::fs::canonicalize(&d).unwrap(), None)
        }
        None => {
            let t = tempfile::tempdir().unwrap();
            (t.path().to_path_buf(), Some(t))
        }
    }
}

fn file_url(p: &Path) -> String {
    format!("file://{}", p.display())
}

#[test]
#[ignore = "needs headless Chromium: run scripts/html-check.sh"]
fn index_html_renders_in_chromium_without_errors_and_sorts() {
    let (dir, _keep) = work_dir();
    let (sections, records) = series();
    let page = dir.join("index.html");
    std::fs::write(&page, html_index("Browser check <series>", &sections)).unwrap();

    // 1. Screenshot: not blank, curves drawn.
    let shot = dir.join("screenshot.png");
    let (_, log) = run(
        &dir,
        "shot",
        &[
            format!("--window-size={},{}", WINDOW.0, WINDOW.1),
            format!("--screenshot={}", shot.display()),
        ],
        &file_url(&page),
    );
    let img = Pixmap::load_png(&shot).expect("no screenshot");
    assert_eq!((img.width(), img.height()), WINDOW);
    let px = img.pixels();
    let ink = px
        .iter()
        .filter(|p| p.red() < 245 || p.green() < 245 || p.blue() < 245)
        .count();
    let share = ink as f64 / px.len() as f64;
    assert!(
        share > MIN_INK,
        "screenshot nearly blank: {:.1} % ink",
        100.0 * share
    );
    let curve = px
        .iter()
        .filter(|p| {
            let d = (i32::from(p.red()) - i32::from(X_COLOR.0)).abs()
                + (i32::from(p.green()) - i32::from(X_COLOR.1)).abs()
                + (i32::from(p.blue()) - i32::from(X_COLOR.2)).abs();
            d < 40
        })
        .count();
    assert!(
        curve >= MIN_CURVE_PIXELS,
        "only {curve} pixels of the x curves' colour"
    );
    let problems = page_problems("data-sort-ready=\"1\"", &log);
    assert!(
        problems.is_empty(),
        "while taking the screenshot: {problems:?}"
    );

    // 2. The DOM after load, sorted by the address: no errors, rows in
    // descending HIC15 order.
    let (dom, log) = run(
        &dir,
        "dom",
        &["--dump-dom".to_string()],
        &format!("{}#sort=-hic15", file_url(&page)),
    );
    let problems = page_problems(&dom, &log);
    assert!(problems.is_empty(), "{problems:?}");
    let mut expected = records.clone();
    expected.sort_by(|a, b| b.1.total_cmp(&a.1));
    let body = &dom[dom.find("<tbody>").unwrap()..dom.find("</tbody>").unwrap()];
    let order: Vec<String> = body
        .split("<tr>")
        .skip(1)
        .map(|r| {
            // <td data-v="..."><a href="#test-N">NAME</a></td>
            let link = &r[r.find("<a ").unwrap()..];
            link[link.find('>').unwrap() + 1..link.find("</a>").unwrap()].to_string()
        })
        .collect();
    let expected_names: Vec<String> = expected
        .iter()
        .map(|(n, _)| {
            n.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
        })
        .collect();
    assert_eq!(order, expected_names, "rows after #sort=-hic15");
    assert!(dom.contains("aria-sort=\"descending\""));

    // 3. Negative control: a script error must be caught by these checks.
    let broken = dir.join("broken.html");
    let html = html_index("broken", &sections).replace(
        "</body>",
        "<script>console.log(\"checked\"); undefinedFunction();</script></body>",
    );
    std::fs::write(&broken, html).unwrap();
    let (dom, log) = run(
        &dir,
        "broken",
        &["--dump-dom".to_string()],
        &file_url(&broken),
    );
    let problems = page_problems(&dom, &log);
    assert!(
        problems.iter().any(|p| p.starts_with("script error"))
            && problems.iter().any(|p| p.starts_with("console")),
        "a broken page passed: {problems:?}"
    );
    eprintln!(
        "browser check: {:.1} % ink, {curve} curve pixels; files in {}",
        100.0 * share,
        dir.display()
    );
}
