//! What the editor tests share.

use egui_kittest::Harness;
use posespace::ui::EditorApp;
use std::time::{Duration, Instant};

/// Runs frames until the editor has no job in flight and the pose-space view is not computing, then
/// two more so the last results are drawn. An editor still busy after a minute (far longer than
/// any job here takes on a loaded machine) fails the test: it would never fall idle for a user
/// either.
pub fn settle(harness: &mut Harness<'static, EditorApp>) {
    let started = Instant::now();
    loop {
        harness.run_steps(2);
        let state = harness.state();
        let (busy, computing) = (state.is_busy(), state.views.pose_space.is_computing());
        if !busy && !computing {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the editor did not fall idle in 60 s (a job in flight: {busy}, a slice computing: {computing})"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.run_steps(2);
}
