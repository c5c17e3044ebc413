//! The real window: `halfstep` with no arguments under Xvfb (set HALFSTEP_XVFB=1; needs
//! xvfb-run, xauth, the X11 client libraries and a Vulkan or GL driver such as lavapipe).
//! Without a display it must say so in one line and exit 2.

#![cfg(feature = "gui")]

use std::process::Command;

fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("halfstep-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn without_a_display_it_says_so_and_exits_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_halfstep"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env("HALFSTEP_CONFIG_DIR", tmpdir("nodisplay"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("no display")
            && err.contains("headless commands")
            && err.contains("xvfb-run")
            && err.contains("halfstep figures"),
        "{err}"
    );
}

#[test]
fn opens_a_real_window_under_xvfb() {
    if std::env::var("HALFSTEP_XVFB").as_deref() != Ok("1") {
        eprintln!("skipped: set HALFSTEP_XVFB=1 to open a real window under xvfb-run");
        return;
    }
    let rt = tmpdir("xdg");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&rt, std::fs::Permissions::from_mode(0o700));
    }
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_halfstep"))
        .env("HALFSTEP_SMOKE_FRAMES", "40")
        .env("HALFSTEP_SMOKE_IDLE_S", "1.5")
        .env("HALFSTEP_CONFIG_DIR", tmpdir("xvfb"))
        .env("XDG_RUNTIME_DIR", &rt)
        .output()
        .expect("xvfb-run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("40 frames") || err.contains("41 frames"),
        "{err}"
    );
    // Idle after scrubbing: render on demand means no frame and (almost) no CPU.
    let idle = err
        .lines()
        .find(|l| l.contains("idle 1.5 s"))
        .unwrap_or_else(|| panic!("no idle report: {err}"));
    assert!(idle.contains(": 0 frames painted"), "{idle}");
    if cfg!(target_os = "linux") {
        let cpu_ms: f64 = idle
            .rsplit("CPU ")
            .next()
            .and_then(|s| s.trim_end_matches(" ms").parse().ok())
            .unwrap_or_else(|| panic!("no CPU figure: {idle}"));
        assert!(cpu_ms <= 150.0, "CPU while idle: {idle}");
    }
    eprintln!(
        "{}",
        err.lines()
            .filter(|l| l.contains("frames"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn a_drag_under_xvfb_reports_its_frames_and_latency_then_idles() {
    if std::env::var("HALFSTEP_XVFB").as_deref() != Ok("1") {
        eprintln!("skipped: set HALFSTEP_XVFB=1 to open a real window under xvfb-run");
        return;
    }
    let rt = tmpdir("xdg-drag");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&rt, std::fs::Permissions::from_mode(0o700));
    }
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_halfstep"))
        .env("HALFSTEP_SMOKE_DRAG", "1")
        .env("HALFSTEP_SMOKE_FRAMES", "30")
        .env("HALFSTEP_SMOKE_IDLE_S", "1.0")
        .env("HALFSTEP_CONFIG_DIR", tmpdir("xvfb-drag"))
        .env("XDG_RUNTIME_DIR", &rt)
        .output()
        .expect("xvfb-run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let drag = err
        .lines()
        .find(|l| l.starts_with("halfstep: drag: 31 drag steps"))
        .unwrap_or_else(|| panic!("no drag report: {err}"));
    // The last drag step's recording reached the screen (a finite latency was measured) and the
    // background re-simulation then left the window idle.
    let latency: f64 = drag
        .split("on screen ")
        .nth(1)
        .and_then(|s| s.split(" ms").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no latency: {drag}"));
    assert!(latency > 0.0 && latency < 5000.0, "{drag}");
    let idle = err
        .lines()
        .find(|l| l.contains("idle 1.0 s"))
        .unwrap_or_else(|| panic!("no idle report: {err}"));
    assert!(idle.contains(": 0 frames painted"), "{idle}");
    eprintln!(
        "{}",
        err.lines()
            .filter(|l| l.contains("frames") || l.contains("drag"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}
