//! `humos eval --report DIR`, run as a user runs it: the HTML page's table
//! rows and plots, no external resources, identical bytes on a rerun, a
//! foreign folder refused, file names escaped, failed files listed.
//! (`.ci/browser-check` opens the same page in headless Chromium.)

mod util;

use std::path::{Path, PathBuf};

use util::{humos, reference};

/// The bundled example motions and the two reference vectors.
fn inputs() -> Vec<String> {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/motions");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&examples)
        .expect("examples/motions is readable")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "npz"))
        .collect();
    files.sort();
    files.push(reference("ref_bounce.npz"));
    files.push(reference("ref_shuffle.npz"));
    files.iter().map(|p| p.display().to_string()).collect()
}

/// Runs `humos eval --report <dir> <files...>`; returns the run and the
/// page (empty if not written).
fn eval_report(dir: &Path, files: &[String]) -> (util::Run, String) {
    let mut args = vec![
        "eval".to_string(),
        "--quiet".into(),
        "--report".into(),
        dir.display().to_string(),
    ];
    args.extend(files.iter().cloned());
    let run = humos(&args);
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap_or_default();
    (run, page)
}

/// The rows of `<tbody id="sequences">`.
fn rows(page: &str) -> usize {
    let start = page
        .find(r#"<tbody id="sequences">"#)
        .expect("the page has tbody#sequences");
    let body = &page[start..];
    let end = body.find("</tbody>").expect("tbody is closed");
    body[..end].matches("<tr").count()
}

#[test]
fn the_report_has_a_row_and_four_plots_per_sequence() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path().join("report");
    let files = inputs();
    assert_eq!(files.len(), 6, "four examples and two reference files");
    let (run, page) = eval_report(&dir, &files);
    assert_eq!(run.code, Some(0), "stderr:\n{}", run.stderr);
    assert!(
        run.stderr.contains(&format!(
            "humos: report written to {}",
            dir.join("index.html").display()
        )),
        "stderr:\n{}",
        run.stderr
    );
    assert!(dir.join(".humos-report").is_file());
    assert_eq!(rows(&page), files.len());
    assert_eq!(page.matches("<section class=\"seq\"").count(), files.len());
    assert_eq!(page.matches("<svg ").count(), 4 * files.len());
    assert_eq!(page.matches("<title>").count(), 1 + 4 * files.len());
    assert!(page.contains("<tfoot><tr><th scope=\"row\">aggregate (6 files, pooled)"));
    assert!(page.contains("What each metric means"));
    // The shuffle's numbers, as the table prints them.
    assert!(
        page.contains("<td data-v=\"25.1"),
        "BoS dist of ref_shuffle"
    );
    // Self-contained: nothing to fetch.
    for needle in [
        "src=\"http",
        "href=\"http",
        "src='http",
        "href='http",
        "url(",
        "@import",
    ] {
        assert!(!page.contains(needle), "the page references {needle}");
    }
    assert!(!page.contains("http://") && !page.contains("https://"));
    // Undefined values are a dash, never NaN.
    assert!(!page.contains("NaN") && !page.contains(">inf<") && !page.contains("\"inf\""));
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let files = inputs();
    let (first_run, first) = eval_report(&tmp.path().join("a"), &files);
    assert_eq!(first_run.code, Some(0), "stderr:\n{}", first_run.stderr);
    let (_, second) = eval_report(&tmp.path().join("b"), &files);
    assert!(first == second, "two runs wrote different pages");
    // A previous report is overwritten, with the same bytes.
    let (rerun, third) = eval_report(&tmp.path().join("a"), &files);
    assert_eq!(rerun.code, Some(0), "stderr:\n{}", rerun.stderr);
    assert!(first == third);
}

#[test]
fn a_folder_with_other_files_is_refused() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path().join("mine");
    std::fs::create_dir(&dir).expect("mkdir");
    std::fs::write(dir.join("thesis.tex"), "precious").expect("write");
    let (run, _) = eval_report(&dir, &inputs()[..1]);
    assert_eq!(run.code, Some(2), "stderr:\n{}", run.stderr);
    assert!(
        run.stderr
            .contains("is not empty and holds no humos report"),
        "stderr:\n{}",
        run.stderr
    );
    assert!(!dir.join("index.html").exists());
    assert_eq!(
        std::fs::read_to_string(dir.join("thesis.tex")).expect("still there"),
        "precious"
    );
    // A file where the folder should be is refused too.
    let (run, _) = eval_report(&dir.join("thesis.tex"), &inputs()[..1]);
    assert_eq!(run.code, Some(2), "stderr:\n{}", run.stderr);
}

#[test]
fn markup_in_file_names_is_escaped_and_failed_files_are_listed() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let odd = tmp.path().join(r#"walk<1> & "run".npz"#);
    std::fs::copy(reference("ref_bounce.npz"), &odd).expect("copy");
    let broken = tmp.path().join("broken.npz");
    std::fs::write(&broken, "not an npz").expect("write");
    let dir = tmp.path().join("report");
    let files = [odd.display().to_string(), broken.display().to_string()];
    let (run, page) = eval_report(&dir, &files);
    assert_eq!(run.code, Some(1), "stderr:\n{}", run.stderr);
    assert_eq!(rows(&page), 1, "only the scored file has a row");
    assert!(page.contains(r#"walk&lt;1&gt; &amp; &quot;run&quot;.npz"#));
    assert!(!page.contains("walk<1>"));
    assert!(page.contains(r#"<ul id="errors">"#));
    assert!(page.contains("broken.npz</code>"));
}
