use std::process::ExitCode;

use graspsim::cli::command;

fn main() -> ExitCode {
    graspsim::os::signals::file_size_limit_is_an_error();
    graspsim::os::signals::closed_pipe_ends_quietly();
    if let Some(w) = graspsim::assets::other_checkout_warning() {
        eprintln!("{w}");
    }
    match command::dispatch(command::parse().cmd) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
