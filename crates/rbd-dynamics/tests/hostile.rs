//! Hostile robot files (what an attacker or a broken exporter writes) are refused by every
//! loader entry point with one clear error naming the limit, before the expensive part, and
//! never crash the process (`rbd_dynamics::io::limits`): deep nesting (200,000 levels, and
//! 100,000 inside a `<link>`, which overflowed the stack), a chain of 100,000 links, a 50 MB
//! attribute, too many links, joints, elements or attributes, entity expansion (a document
//! type declaration), and the same for the JSON model (joints, names, size; its nesting is
//! harmless, and so tested). The
//! big inputs are generated here; the small ones are also the fuzzers' seeds
//! (`fuzz/seeds/*_loader/hostile_*`), each of which is refused with the limit its name says.
#![cfg(feature = "std")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rbd_dynamics::io::limits::{self, Limit};
use rbd_dynamics::io::{file, json, urdf, DynDescription, Format, LoadError};
use std::path::{Path, PathBuf};
use std::process::Command;

const LINK: &str = r#"<link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rbd-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(name)
}

/// A robot with `<a>` nested `n` deep after its base link.
fn deep(n: usize) -> String {
    format!("<robot name=\"r\">{LINK}{}{}</robot>", "<a>".repeat(n), "</a>".repeat(n))
}

/// A chain of `n` links `l0 .. l{n}` joined by revolute joints, compactly written.
fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"r\"><link name=\"l0\"/>");
    for i in 1..=n {
        s.push_str(&format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
             <child link=\"l{i}\"/></joint>",
            i - 1
        ));
    }
    s + "</robot>"
}

/// The classic billion laughs: ten levels of ten references each.
fn laughs() -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY l0 \"lol\">\n");
    for i in 1..10 {
        s.push_str(&format!("<!ENTITY l{i} \"{}\">\n", format!("&l{};", i - 1).repeat(10)));
    }
    s + "]>\n<robot name=\"&l9;\">" + LINK + "</robot>\n"
}

/// The limit of a refusal, asserting its format, and that its message is one short line.
fn refused(r: Result<DynDescription, LoadError>, format: Format) -> Limit {
    let e = r.expect_err("a hostile text was loaded");
    let message = e.to_string();
    assert!(!message.contains('\n') && message.len() < 300, "{message}");
    match e {
        LoadError::Refused { format: f, limit, .. } if f == format => limit,
        other => panic!("not a refusal of {format:?}: {other:?} ({message})"),
    }
}

fn urdf_limit(text: &str) -> Limit {
    refused(urdf::parse_dyn(text, "base", &[]), Format::Urdf)
}

#[test]
fn deep_urdf_nesting_is_refused_at_the_limit() {
    assert_eq!(urdf_limit(&deep(200_000)), Limit::Depth);
    let in_link = format!(
        "<robot name=\"r\"><link name=\"base\">{}{}</link></robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    assert_eq!(urdf_limit(&in_link), Limit::Depth);
    // `<robot>` is level 1, its link 2: `<a>` may go 30 deeper, not 31.
    let at = |n: usize| {
        format!(
            "<robot name=\"r\"><link name=\"base\">{}{}</link></robot>",
            "<a>".repeat(n),
            "</a>".repeat(n)
        )
    };
    assert!(!matches!(urdf::parse_dyn(&at(30), "base", &[]), Err(LoadError::Refused { .. })));
    // Refused where the 33rd level starts.
    let column = at(31).match_indices("<a>").nth(30).unwrap().0 + 1;
    let e = urdf::parse_dyn(&at(31), "base", &[]).unwrap_err();
    assert_eq!(
        e,
        LoadError::Refused { format: Format::Urdf, line: 1, column, limit: Limit::Depth }
    );
    // Self-closing elements and comments do not nest.
    let flat = format!("<robot name=\"r\">{LINK}{}<!-- <a><a><a> --></robot>", "<a/>".repeat(100));
    assert!(!matches!(urdf::parse_dyn(&flat, "base", &[]), Err(LoadError::Refused { .. })));
}

#[test]
fn long_urdf_chains_are_refused_by_their_count() {
    // 100,000 links: more than 8 MiB, and more than 1024 links.
    let long = chain(100_000);
    assert!(long.len() > limits::MAX_FILE_BYTES);
    assert_eq!(urdf_limit(&long), Limit::FileSize);
    assert_eq!(urdf_limit(&chain(limits::MAX_LINKS)), Limit::Links);
    // 1023 joints and 1024 links: within the limits, so parsed (the massless links are then
    // refused, as they would be in a chain of two).
    let d = urdf::parse_dyn(&chain(limits::MAX_LINKS - 1), "l1023", &[]);
    assert!(matches!(d, Err(LoadError::BadMass { .. })), "{d:?}");
    let joints: String = (0..=limits::MAX_JOINTS)
        .map(|i| format!("<joint name=\"j{i}\" type=\"fixed\"><parent link=\"base\"/><child link=\"base\"/></joint>"))
        .collect();
    assert_eq!(urdf_limit(&format!("<robot name=\"r\">{LINK}{joints}</robot>")), Limit::Joints);
    // Elements anywhere count against their own limit.
    let many = format!(
        "<robot name=\"r\">{LINK}<gazebo>{}</gazebo></robot>",
        "<a/>".repeat(limits::MAX_ELEMENTS)
    );
    assert_eq!(urdf_limit(&many), Limit::Elements);
}

#[test]
fn huge_urdf_values_are_refused() {
    let attribute =
        |n: usize| format!("<robot name=\"r\">{LINK}<link name=\"{}\"/></robot>", "x".repeat(n));
    assert_eq!(urdf_limit(&attribute(50_000_000)), Limit::FileSize);
    assert_eq!(urdf_limit(&attribute(limits::MAX_VALUE_BYTES + 1)), Limit::ValueSize);
    assert!(!matches!(
        urdf::parse_dyn(&attribute(limits::MAX_VALUE_BYTES), "base", &[]),
        Err(LoadError::Refused { .. })
    ));
    let big = "y".repeat(limits::MAX_VALUE_BYTES + 1);
    for text in [
        format!("<robot name=\"r\">{LINK}<{big}/></robot>"),
        format!("<robot name=\"r\">{LINK}<link {big}=\"1\"/></robot>"),
        format!("<robot name=\"r\">{LINK}<a>{big}</a></robot>"),
        format!("<robot name=\"r\">{LINK}<a><![CDATA[{big}]]></a></robot>"),
        format!("<robot name='r'>{LINK}<link name='{big}"),
    ] {
        assert_eq!(urdf_limit(&text), Limit::ValueSize, "{}", &text[..60]);
    }
    let attributes: String = (0..=limits::MAX_ATTRIBUTES).map(|i| format!(" a{i}=\"1\"")).collect();
    assert_eq!(
        urdf_limit(&format!("<robot name=\"r\"{attributes}>{LINK}</robot>")),
        Limit::Attributes
    );
    // A long comment is fine.
    let comment = format!("<robot name=\"r\"><!-- {big} -->{LINK}</robot>");
    assert!(!matches!(urdf::parse_dyn(&comment, "base", &[]), Err(LoadError::Refused { .. })));
}

#[test]
fn entity_expansion_is_refused() {
    assert_eq!(urdf_limit(&laughs()), Limit::Doctype);
    for dtd in [
        "<!DOCTYPE robot SYSTEM \"file:///etc/passwd\">",
        "<!DOCTYPE robot [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>",
        "<!ENTITY x \"y\">",
    ] {
        assert_eq!(
            urdf_limit(&format!("<?xml version=\"1.0\"?>{dtd}<robot name=\"r\">{LINK}</robot>")),
            Limit::Doctype
        );
    }
    let e = urdf::parse_dyn(&laughs(), "base", &[]).unwrap_err().to_string();
    assert_eq!(
        e,
        "URDF refused at line 2, column 1: a document type declaration (<!DOCTYPE ...>): a URDF \
         has none, and its entities could expand without bound (the loaders' limit)"
    );
}

/// A JSON model of `n` copies of the Panda's first joint.
fn json_joints(n: usize) -> String {
    let text = std::fs::read_to_string(fixture("panda_public.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let joint = v["model"]["joints"][0].clone();
    let mut model = v["model"].clone();
    model["joints"] = serde_json::Value::Array(vec![joint; n]);
    model.as_object_mut().unwrap().remove("nq");
    model.as_object_mut().unwrap().remove("nv");
    serde_json::json!({"model": model}).to_string()
}

#[test]
fn hostile_json_models_are_refused() {
    let json_limit = |text: &str| refused(json::parse_dyn(text), Format::Json);
    // Nesting is harmless: skipped without recursion where unknown, a type error at once
    // where a number belongs.
    let deep = |n: usize| format!("{}{}", "[".repeat(n), "]".repeat(n));
    let text = std::fs::read_to_string(fixture("panda_public.json")).unwrap();
    let unknown =
        text.replacen("\"model\":", &format!("\"extra\": {}, \"model\":", deep(100_000)), 1);
    assert_eq!(json::parse_dyn(&unknown).unwrap(), json::parse_dyn(&text).unwrap());
    let known = text.replacen("\"linear\": [", &format!("\"linear\": [{},", deep(100_000)), 1);
    let e = json::parse_dyn(&known).unwrap_err();
    assert!(matches!(e, LoadError::Parse { format: Format::Json, .. }), "{e:?}");
    assert_eq!(json_limit(&json_joints(limits::MAX_JOINTS + 1)), Limit::Joints);
    // Exactly the limit reads (and then fails on the parents, which repeat).
    assert!(!matches!(
        json::parse_dyn(&json_joints(limits::MAX_JOINTS)),
        Err(LoadError::Refused { .. })
    ));
    let name = "n".repeat(limits::MAX_VALUE_BYTES + 1);
    assert_eq!(
        json_limit(&text.replacen("\"panda_joint1\"", &format!("\"{name}\""), 1)),
        Limit::ValueSize
    );
    let padded = format!("{}{}", " ".repeat(limits::MAX_FILE_BYTES), text);
    assert_eq!(json_limit(&padded), Limit::FileSize);
}

/// Writes `text` to a temporary file named `name`.
fn write(name: &str, text: &str) -> PathBuf {
    let p = temp(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn files_are_read_no_further_than_the_limit() {
    // 50 MB of attribute: refused after reading 8 MiB + 1 bytes, naming the file.
    let attr = write(
        "attr.urdf",
        &format!("<robot name=\"r\">{LINK}<link name=\"{}\"/></robot>", "x".repeat(50_000_000)),
    );
    let deep_file = write("deep.urdf", &deep(200_000));
    let path = attr.display().to_string();
    for e in [
        urdf::load_dyn(&attr, "base", &[]).unwrap_err(),
        file::load_dyn(&attr, Some("base")).unwrap_err(),
        json::load_dyn(&attr).unwrap_err(),
    ] {
        assert_eq!(e, LoadError::TooLarge { path: path.clone(), max: limits::MAX_FILE_BYTES });
    }
    for r in [urdf::load_dyn(&deep_file, "base", &[]), file::load_dyn(&deep_file, Some("base"))] {
        assert_eq!(refused(r, Format::Urdf), Limit::Depth);
    }
    // A file with no extension goes by its first character, and is refused the same way.
    let bare = write("deep", &deep(200_000));
    assert_eq!(refused(file::load_dyn(&bare, Some("base")), Format::Urdf), Limit::Depth);
    let _ = std::fs::remove_file(attr);
}

/// Runs `rbd-model ARGS`; asserts exit status 2 and one `error:` line containing `expect`.
fn refused_by_the_binary(args: &[&str], expect: &str) {
    let done = Command::new(env!("CARGO_BIN_EXE_rbd-model")).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("error: ") && err.contains(expect), "{args:?}: {err}");
}

#[test]
fn the_command_line_refuses_with_one_line() {
    let states = write("states.json", "{\"states\": []}");
    let out = temp("out.json");
    for (name, text, expect) in [
        ("deep_cli.urdf", deep(200_000), "elements nested deeper than 32 levels"),
        ("laughs_cli.urdf", laughs(), "document type declaration"),
        ("chain_cli.urdf", chain(100_000), "is larger than 8388608 bytes"),
    ] {
        let model = write(name, &text);
        let (m, s, o) = (model.to_str().unwrap(), states.to_str().unwrap(), out.to_str().unwrap());
        let args = ["dynamics", "--model", m, "--ee", "base", "--states", s, "--out", o];
        refused_by_the_binary(&args, expect);
    }
}

/// The seed files of a fuzz target.
fn seeds(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds").join(target);
    let mut out: Vec<PathBuf> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    out.sort();
    out
}

/// The limit a hostile seed's name announces (`hostile_<limit>_...`).
fn announced(path: &Path) -> Option<Limit> {
    let name = path.file_name()?.to_str()?.strip_prefix("hostile_")?;
    let all = [
        ("depth", Limit::Depth),
        ("value", Limit::ValueSize),
        ("attributes", Limit::Attributes),
        ("links", Limit::Links),
        ("joints", Limit::Joints),
        ("doctype", Limit::Doctype),
    ];
    all.into_iter().find(|(k, _)| name.split('_').next() == Some(*k)).map(|(_, l)| l)
}

#[test]
fn the_fuzzers_hostile_seeds_are_refused_with_their_limit() {
    let mut hostile = 0;
    for p in seeds("urdf_loader") {
        // The fuzz target's input: the end-effector frame, a newline, the document.
        let data = std::fs::read_to_string(&p).unwrap();
        let (ee, text) = data.split_once('\n').unwrap();
        let r = urdf::parse_dyn(text, ee, &[]);
        match announced(&p) {
            Some(limit) => {
                hostile += 1;
                assert_eq!(refused(r, Format::Urdf), limit, "{}", p.display());
            }
            None => assert!(r.is_ok(), "{}: {r:?}", p.display()),
        }
    }
    for p in seeds("json_loader") {
        let r = json::parse_dyn(&std::fs::read_to_string(&p).unwrap());
        match announced(&p) {
            Some(limit) => {
                hostile += 1;
                assert_eq!(refused(r, Format::Json), limit, "{}", p.display());
            }
            None => assert!(r.is_ok(), "{}: {r:?}", p.display()),
        }
    }
    assert!(hostile >= 8, "{hostile} hostile seeds");
}
