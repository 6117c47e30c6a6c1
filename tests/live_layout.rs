//! The payload layouts other languages match (docs/live.md, examples/live_publisher.py): size,
//! alignment and every field offset, and what iceoryx2 records for the services (type name,
//! size, alignment).

use std::mem::{align_of, offset_of, size_of};

use headsteer::live::ipc::{self, INPUT_QOS, STATE_QOS};
use headsteer::live::{
    HealthCounters, INPUT_TYPE_NAME, InputSample, MAX_JOINTS, PoseSample, STATE_TYPE_NAME,
    StateSample,
};

#[test]
fn input_sample_layout() {
    assert_eq!(size_of::<InputSample>(), 72);
    assert_eq!(align_of::<InputSample>(), 8);
    let offsets = [
        offset_of!(InputSample, x),
        offset_of!(InputSample, y),
        offset_of!(InputSample, z),
        offset_of!(InputSample, roll),
        offset_of!(InputSample, pitch),
        offset_of!(InputSample, yaw),
        offset_of!(InputSample, sequence),
        offset_of!(InputSample, timestamp_ns),
        offset_of!(InputSample, buttons),
        offset_of!(InputSample, reserved),
    ];
    assert_eq!(offsets, [0, 8, 16, 24, 32, 40, 48, 56, 64, 68]);
}

#[test]
fn pose_and_counters_layout() {
    assert_eq!(size_of::<PoseSample>(), 56);
    assert_eq!(align_of::<PoseSample>(), 8);
    assert_eq!([offset_of!(PoseSample, position), offset_of!(PoseSample, orientation)], [0, 24]);

    assert_eq!(size_of::<HealthCounters>(), 80);
    assert_eq!(align_of::<HealthCounters>(), 8);
    let offsets = [
        offset_of!(HealthCounters, accepted),
        offset_of!(HealthCounters, refused_non_finite),
        offset_of!(HealthCounters, refused_out_of_range),
        offset_of!(HealthCounters, refused_sequence),
        offset_of!(HealthCounters, refused_timestamp),
        offset_of!(HealthCounters, watchdog_trips),
        offset_of!(HealthCounters, late_ticks),
        offset_of!(HealthCounters, worst_lateness_ns),
        offset_of!(HealthCounters, missed_deadlines),
        offset_of!(HealthCounters, last_sequence),
    ];
    assert_eq!(offsets, [0, 8, 16, 24, 32, 40, 48, 56, 64, 72]);
}

#[test]
fn state_sample_layout() {
    assert_eq!(MAX_JOINTS, 64);
    assert_eq!(size_of::<StateSample>(), 896);
    assert_eq!(align_of::<StateSample>(), 8);
    let offsets = [
        offset_of!(StateSample, time),
        offset_of!(StateSample, tick),
        offset_of!(StateSample, steps),
        offset_of!(StateSample, phase),
        offset_of!(StateSample, health),
        offset_of!(StateSample, head),
        offset_of!(StateSample, base),
        offset_of!(StateSample, com),
        offset_of!(StateSample, zmp),
        offset_of!(StateSample, cop),
        offset_of!(StateSample, n_joints),
        offset_of!(StateSample, failures),
        offset_of!(StateSample, command),
        offset_of!(StateSample, filtered),
        offset_of!(StateSample, counters),
        offset_of!(StateSample, q),
    ];
    assert_eq!(offsets, [0, 8, 16, 24, 28, 32, 88, 144, 168, 184, 200, 204, 208, 256, 304, 384]);
    // No hidden padding: the fields add up to the size.
    assert_eq!(384 + 8 * MAX_JOINTS, size_of::<StateSample>());
}

#[test]
fn iceoryx2_records_the_explicit_type_names() {
    let prefix = format!("headsteer-layout-{}", std::process::id());
    let node = ipc::node("headsteer-layout-test").unwrap();
    let input =
        ipc::payload_type::<InputSample>(&node, &ipc::input_service(&prefix), INPUT_QOS).unwrap();
    assert_eq!(input, (INPUT_TYPE_NAME.to_string(), 72, 8));
    let state =
        ipc::payload_type::<StateSample>(&node, &ipc::state_service(&prefix), STATE_QOS).unwrap();
    assert_eq!(state, (STATE_TYPE_NAME.to_string(), 896, 8));
}

#[test]
fn a_sample_round_trips_through_shared_memory() {
    let prefix = format!("headsteer-roundtrip-{}", std::process::id());
    let node = ipc::node("headsteer-roundtrip-test").unwrap();
    let sub = ipc::input_subscriber(&node, &prefix).unwrap();
    let publisher = ipc::input_publisher(&node, &prefix).unwrap();
    let sent = InputSample::new(
        &headsteer::Command { axes: [0.5, -0.25, 1.0, -1.0, 0.125, -0.0625], buttons: 0b101 },
        42,
        1_234_567_890,
    );
    ipc::send(&publisher, sent).unwrap();
    let mut got = Vec::new();
    ipc::drain(&sub, |s| got.push(*s)).unwrap();
    assert_eq!(got, vec![sent]);
}
