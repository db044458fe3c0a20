//! `mecanum-mrac`: parses the command line, sets up the process (logging, a private `XDG_RUNTIME_DIR` for
//! the commands that draw, the signal handlers), runs the command (`cli/`, one file each) and turns its error
//! into one message and the exit status `mecanum_mrac::exit` decides.

mod cli;

use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

fn init_logging() {
    env_logger::Builder::from_env(
        env_logger::Env::default()
            // This workspace's crates say what they do at Info; wgpu-hal logs every backend it probes and
            // fails as an error; egui-wgpu warns that the HUD's frames are sRGB, which they are by design.
            .default_filter_or(
                "warn,mecanum_mrac=info,mecanum_core=info,mecanum_scene=info,mecanum_io=info,\
                 mecanum_render=info,mecanum_runs=info,mecanum_viewer=info,wgpu_core=error,wgpu_hal=off,\
                 naga=error,egui_wgpu=error",
            ),
    )
    .format(|out, record| {
        let level = match record.level() {
            log::Level::Warn => "warning".to_string(),
            other => other.as_str().to_lowercase(),
        };
        writeln!(out, "{level}: {}", record.args())
    })
    .init();
}

/// A private runtime directory made for this process because `XDG_RUNTIME_DIR` was unset or empty; removed
/// when dropped. Without one, the Wayland client library that Mesa's Vulkan drivers load prints
/// "error: XDG_RUNTIME_DIR is invalid or not set" even though nothing is wrong.
struct RuntimeDir(#[allow(dead_code)] tempfile::TempDir);

/// Points `XDG_RUNTIME_DIR` at a new private (0700) directory when it is unset or empty.
///
/// # Safety
/// Sets an environment variable: call it before any other thread is started (first thing in `main`).
unsafe fn ensure_runtime_dir() -> std::io::Result<Option<RuntimeDir>> {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|v| !v.is_empty()) {
        return Ok(None);
    }
    let dir = tempfile::Builder::new()
        .prefix("mecanum-mrac-runtime-")
        .tempdir()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o700))?;
    }
    // SAFETY: the caller guarantees no other thread runs yet, so nothing reads the environment concurrently.
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir.path()) };
    Ok(Some(RuntimeDir(dir)))
}

fn main() -> ExitCode {
    init_logging();
    // No command is `view` with every default: the defaults are written once, in `cli::view`.
    let command = match cli::Cli::parse().command {
        Some(command) => command,
        None => match cli::Cli::parse_from(["mecanum-mrac", "view"]).command {
            Some(command) => command,
            None => return ExitCode::FAILURE,
        },
    };
    let runtime_dir = if command.draws() {
        // SAFETY: first thing in main, before the signal thread or any other is started.
        match unsafe { ensure_runtime_dir() } {
            Ok(dir) => dir,
            Err(e) => {
                log::warn!("cannot make a private XDG_RUNTIME_DIR: {e}");
                None
            }
        }
    } else {
        None
    };
    if let Err(e) = mecanum_mrac::interrupt::install() {
        log::error!("cannot install the signal handlers: {e}");
        return ExitCode::from(mecanum_mrac::exit::ExitClass::Failure.code());
    }
    let result = command.exec();
    drop(runtime_dir);
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            if !error.class.is_silent() {
                eprintln!("error: {error}");
            }
            ExitCode::from(error.class.code())
        }
    }
}
