//! A `headsteer live` killed with SIGKILL leaves its shared memory behind (`/dev/shm/iox2_*`,
//! `/tmp/iceoryx2/`); a restart removes it and runs, however often it happens, and so do
//! publishers killed the same way (more of them than the service has publisher slots).
//! Alone in its test binary: another test's node creation would clean the leftovers first.

mod live_support;

use std::time::Duration;

use headsteer::live::ipc;
use live_support::*;

const S: Duration = Duration::from_secs(1);

#[test]
fn sigkill_leftovers_do_not_stop_a_restart() {
    let p = prefix("restart");
    let mut watch = StateWatch::new(&p);
    // Three kills in a row: more dead state publishers than the service's two slots.
    for round in 0..3 {
        let mut live = spawn_live(&p, &[]);
        watch.until("a state of the new process", 20 * S, |s| s.tick >= 20);
        live.kill().unwrap();
        live.wait().unwrap();
        assert!(ipc::dead_nodes().unwrap() >= 1, "round {round}: the kill left a dead node");
        // Forget the old process's states.
        watch.for_a_while(Duration::from_millis(50));
        watch.seen.clear();
    }
    let live = spawn_live(&p, &["--json"]);
    let s = watch.until("a state after the restart", 20 * S, |s| s.tick >= 1);
    assert!(s.tick < 2000);
    // Publishers killed five times (the input service has four publisher slots).
    for _ in 0..5 {
        let mut keys = Keyboard::spawn(&p);
        keys.press(b"w");
        watch.until("its command", 10 * S, |s| fresh(s) && s.command[0] == 0.25);
        keys.kill();
        watch.until("the watchdog", 10 * S, watchdog);
    }
    let mut keys = Keyboard::spawn(&p);
    keys.press(b"ww");
    watch.until("the sixth publisher's command", 10 * S, |s| fresh(s) && s.command[0] == 0.5);
    keys.close();
    signal(&live, "TERM");
    let out = wait_output(live, 30 * S);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let r = report(&out);
    assert_eq!(r["stopped_by"], "signal");
    assert!(err.contains("removed the leftovers of"), "the restart reported the cleanup: {err}");
}
