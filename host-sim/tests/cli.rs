//! End-to-end tests of the `ftic-sim` binary: the paper's Fig. 6 scenarios through `run --json`,
//! byte-identical traces for a seed, bad scenario files, sweeps, shards and merging.

use std::path::PathBuf;
use std::process::Command;

fn sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ftic-sim"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ftic-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run_json(builtin: &str) -> serde_json::Value {
    let out = sim()
        .args(["run", "--builtin", builtin, "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{builtin}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn t_en(v: &serde_json::Value, uid: u64) -> Vec<u64> {
    let car = v["cars"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["uid"] == uid)
        .unwrap();
    assert!(car["crossed_slot"].is_u64(), "car {uid} crossed");
    assert!(car["mode"].is_string());
    car["t_en_all"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap())
        .collect()
}

#[test]
fn fig6_scenarios_report_the_papers_t_en() {
    for (name, want) in [("fig6b", 5), ("fig6c", 7), ("fig6d", 5)] {
        let v = run_json(name);
        assert_eq!(v["collisions"], 0, "{name}");
        assert_eq!(v["liveness_violations"], 0, "{name}");
        assert_eq!(v["cars"][0]["t_en"], want, "{name}");
        assert_eq!(v["cars"][1]["t_en"], want, "{name}");
    }
    let v = run_json("fig6a");
    assert_eq!(v["collisions"], 0);
    assert_eq!(v["liveness_violations"], 0);
    assert_eq!(t_en(&v, 1), vec![3]);
    // C2 follows C1 in their round (follow in order, PROTOCOL §18); the late C3 waits for an
    // exit and crosses by the SD rule (the paper's two rounds: tests/tests/suite/time_diagrams.rs)
    assert_eq!(t_en(&v, 2), vec![3]);
    assert_eq!(t_en(&v, 3), Vec::<u64>::new());
}

#[test]
fn same_seed_gives_byte_identical_traces_and_another_seed_does_not() {
    let trace = |seed: &str, name: &str| {
        let p = tmp(name);
        let out = sim()
            .args(["run", "--random", "4242", "--seed", seed, "--trace"])
            .arg(&p)
            .output()
            .unwrap();
        assert!(out.status.success());
        std::fs::read(&p).unwrap()
    };
    let a = trace("9", "a.jsonl");
    let b = trace("9", "b.jsonl");
    let c = trace("10", "c.jsonl");
    assert!(!a.is_empty());
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn bad_scenario_files_are_rejected_naming_the_field() {
    let good = sim()
        .args(["export", "--builtin", "fig6b"])
        .output()
        .unwrap();
    let good = String::from_utf8(good.stdout).unwrap();
    for (edit, field) in [
        (
            good.replacen("speed = 12.0", "speed = -1.0", 1),
            "cars[0].speed",
        ),
        (
            good.replacen("speed = 12.0", "speed = nan", 1),
            "cars[0].speed",
        ),
        (good.replacen("clane = 1", "clane = 7", 1), "cars[0].clane"),
        (
            good.replacen("max_slots = 600", "max_slots = 600\nturbo = true", 1),
            "turbo",
        ),
    ] {
        let p = tmp("bad.toml");
        std::fs::write(&p, edit).unwrap();
        let out = sim().arg("run").arg(&p).output().unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(&format!("`{field}`")), "{field}: {err}");
    }
}

#[test]
fn small_sweep_is_safe_and_shards_merge_into_the_single_run() {
    let whole = tmp("whole.csv");
    let out = sim()
        .args(["sweep", "--runs", "300", "--unsigned", "--quiet", "--out"])
        .arg(&whole)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("collisions 0") && text.contains("liveness violations 0"),
        "{text}"
    );
    let mut parts = Vec::new();
    for k in 1..=3 {
        let p = tmp(&format!("part{k}.csv"));
        let out = sim()
            .args([
                "sweep",
                "--runs",
                "300",
                "--unsigned",
                "--quiet",
                "--shard",
                &format!("{k}/3"),
                "--out",
            ])
            .arg(&p)
            .output()
            .unwrap();
        assert!(out.status.success());
        parts.push(p);
    }
    let merged = tmp("merged.csv");
    let out = sim()
        .arg("merge")
        .args(&parts)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        std::fs::read(&whole).unwrap(),
        std::fs::read(&merged).unwrap()
    );
    // a shard given twice is refused
    let out = sim()
        .arg("merge")
        .args([&parts[0], &parts[0]])
        .arg("--out")
        .arg(tmp("dup.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn diagram_prints_the_exchange_and_writes_svg() {
    let svg = tmp("fig6c.svg");
    let out = sim()
        .args(["diagram", "--builtin", "fig6c", "--svg"])
        .arg(&svg)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let c2 = text.lines().find(|l| l.starts_with("C2")).unwrap();
    // C2 loses slots 1..3, sends MSGENTER alone until slot 5, MSGACK in 6, MAINCTRL in 7,
    // then keeps confirming its MSGACK (the ACK linger)
    let cells: Vec<&str> = c2.split_whitespace().skip(1).collect();
    assert_eq!(cells, ["Ex", "Ex", "Ex", "E", "E", "A", "Ma", "a"]);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

/// A seed TOML cannot hold is an error with a message, not an empty export that exits 0.
#[test]
fn export_of_an_unrepresentable_seed_fails_clearly() {
    let out = sim()
        .args([
            "export",
            "--builtin",
            "fig6b",
            "--seed",
            "18446744073709551615",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert!(!out.stderr.is_empty());
}

/// A scenario with cars without V2V runs from a file; in the paper's mode the same file has the
/// connected car commit in front of the human (exit 2), with the mixed-traffic rules it does not.
#[test]
fn a_mixed_scenario_file_runs_and_paper_mode_is_one_switch() {
    let toml = "name = \"m\"\nseed = 3\n[[cars]]\nuid = 1\nclane = 1\nnlane = 3\ndistance_m = 140.0\nspeed = 12.0\n[[cars]]\nuid = 2\nclane = 2\nnlane = 4\ndistance_m = 145.0\nspeed = 12.0\ndriver = \"constant\"\n";
    let safe = tmp("mixed.toml");
    std::fs::write(&safe, toml).unwrap();
    let paper = tmp("mixed-paper.toml");
    std::fs::write(
        &paper,
        toml.replace("seed = 3\n", "seed = 3\n[params]\npaper_mode = true\n"),
    )
    .unwrap();
    let st = sim().arg("run").arg(&safe).output().unwrap().status;
    assert_eq!(st.code(), Some(0));
    let st = sim().arg("run").arg(&paper).output().unwrap().status;
    assert_eq!(st.code(), Some(2));
}
