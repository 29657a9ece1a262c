//! SIGINT, SIGTERM and SIGHUP (the `ctrlc` crate, `termination` feature): a half-written frame
//! (`NAME-000090.png.partial`, see [`crate::capture::write_atomic`]) is removed before the
//! process exits with status 130, so an interrupted capture leaves only whole PNGs. (SIGKILL
//! cannot be caught: the next capture of the same frames removes what it left.)

/// Installs the handler once; if another handler is already installed, leaves it.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        for p in dweet::partial_files() {
            let _ = std::fs::remove_file(p);
        }
        crate::cli::say::err_line("dweet: interrupted");
        std::process::exit(130);
    });
}
