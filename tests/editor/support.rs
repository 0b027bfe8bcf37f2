//! What the editor tests share.

use egui_kittest::Harness;
use posespace::ui::EditorApp;
use std::time::{Duration, Instant};

/// Runs frames until the editor has no job in flight and the pose-space view is not computing (at
/// most a minute, for a loaded machine), then two more so the last results are drawn.
pub fn settle(harness: &mut Harness<'static, EditorApp>) {
    let started = Instant::now();
    loop {
        harness.run_steps(2);
        let state = harness.state();
        let idle = !state.is_busy() && !state.views.pose_space.is_computing();
        if idle || started.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.run_steps(2);
}
