//! The fault state machine against its table: `next` gives every row's state and action for
//! every sample state and event the row names, the rows cover every (state, event) pair
//! exactly once, and the module docs reproduce `TRANSITIONS` verbatim.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_hal::{ActuatorError, SensorError};
use taskspace_servo::{next, Action, Event, Fault, FrameFault, ServoState, TRANSITIONS};

const REASONS: [FrameFault; 3] =
    [FrameFault::Stale, FrameFault::NonFinite(3), FrameFault::Read(SensorError::Timeout)];

const FAULTS: [Fault; 7] = [
    Fault::Sensor(FrameFault::Stale),
    Fault::Controller,
    Fault::Model,
    Fault::Overrun,
    Fault::Actuator(ActuatorError::Bus),
    Fault::Actuator(ActuatorError::Disabled),
    Fault::Collision,
];

/// Sample states of a `ServoState` variant name.
fn states(name: &str) -> Vec<ServoState> {
    match name {
        "Init" => vec![ServoState::Init],
        "Running" => vec![ServoState::Running],
        "Degraded" => [1, 2, 7]
            .iter()
            .zip(REASONS)
            .map(|(&missed, reason)| ServoState::Degraded { missed, reason })
            .collect(),
        "Watchdog" => [0, 3, u32::MAX].iter().map(|&good| ServoState::Watchdog { good }).collect(),
        "Faulted" => FAULTS.iter().map(|&f| ServoState::Faulted(f)).collect(),
        other => panic!("unknown state `{other}` in the table"),
    }
}

/// Sample events of an `Event` variant name.
fn events(name: &str) -> Vec<Event> {
    match name {
        "Frame" => vec![Event::Frame],
        "Rejected" => REASONS.iter().map(|&r| Event::Rejected(r)).collect(),
        "Lost" => REASONS.iter().map(|&r| Event::Lost(r)).collect(),
        "Silent" => vec![Event::Silent],
        "Recovered" => vec![Event::Recovered],
        "Healthy" => vec![Event::Healthy],
        "ModelFault" => vec![Event::ModelFault],
        "LawFault" => vec![Event::LawFault],
        "Overruns" => vec![Event::Overruns],
        "WriteFailed" => {
            vec![
                Event::WriteFailed(ActuatorError::Bus),
                Event::WriteFailed(ActuatorError::Disabled),
            ]
        }
        "Reset" => vec![Event::Reset],
        "Collision" => vec![Event::Collision],
        other => panic!("unknown event `{other}` in the table"),
    }
}

/// The state a row's `to` names, from `state` on `event`.
fn target(to: &str, state: ServoState, event: Event) -> ServoState {
    let reason = match event {
        Event::Rejected(r) | Event::Lost(r) => Some(r),
        _ => None,
    };
    match to {
        "unchanged" => state,
        "Init" => ServoState::Init,
        "Running" => ServoState::Running,
        "Degraded + 1" => {
            let missed = match state {
                ServoState::Degraded { missed, .. } => missed + 1,
                _ => 1,
            };
            ServoState::Degraded { missed, reason: reason.unwrap() }
        }
        "Watchdog" => ServoState::Watchdog { good: 0 },
        "Watchdog + 1" => match state {
            ServoState::Watchdog { good } => ServoState::Watchdog { good: good.saturating_add(1) },
            _ => panic!("`Watchdog + 1` from {state:?}"),
        },
        "Faulted(Sensor)" => ServoState::Faulted(Fault::Sensor(reason.unwrap())),
        "Faulted(Model)" => ServoState::Faulted(Fault::Model),
        "Faulted(Controller)" => ServoState::Faulted(Fault::Controller),
        "Faulted(Overrun)" => ServoState::Faulted(Fault::Overrun),
        "Faulted(Collision)" => ServoState::Faulted(Fault::Collision),
        "Faulted(Actuator)" => match event {
            Event::WriteFailed(e) => ServoState::Faulted(Fault::Actuator(e)),
            _ => panic!("`Faulted(Actuator)` on {event:?}"),
        },
        other => panic!("unknown target `{other}` in the table"),
    }
}

fn names(list: &str) -> impl Iterator<Item = &str> {
    list.split(", ")
}

#[test]
fn next_follows_every_row_of_the_table() {
    for row in TRANSITIONS {
        for state in names(row.from).flat_map(states) {
            for event in names(row.event).flat_map(events) {
                let want = (target(row.to, state, event), row.action);
                assert_eq!(next(state, event), want, "{state:?} on {event:?}: row {row:?}");
            }
        }
    }
}

#[test]
fn the_rows_cover_every_state_and_event_once() {
    let all_states = ["Init", "Running", "Degraded", "Watchdog", "Faulted"];
    let all_events = [
        "Frame",
        "Rejected",
        "Lost",
        "Silent",
        "Recovered",
        "Healthy",
        "ModelFault",
        "LawFault",
        "Overruns",
        "WriteFailed",
        "Reset",
        "Collision",
    ];
    for s in all_states {
        for e in all_events {
            let rows = TRANSITIONS
                .iter()
                .filter(|r| names(r.from).any(|x| x == s) && names(r.event).any(|x| x == e))
                .count();
            assert_eq!(rows, 1, "({s}, {e}) is covered by {rows} rows");
        }
    }
}

#[test]
fn the_module_docs_reproduce_the_table() {
    let source = include_str!("../src/fault.rs");
    let mut doc = String::from("//! | from | event | to | action |\n//! |---|---|---|---|\n");
    for r in TRANSITIONS {
        doc += &format!("//! | {} | {} | {} | {:?} |\n", r.from, r.event, r.to, r.action);
    }
    assert!(source.contains(&doc), "the docs' transition table differs from TRANSITIONS:\n{doc}");
}

#[test]
fn a_degraded_count_grows_by_one_and_never_wraps() {
    let s = ServoState::Degraded { missed: u32::MAX, reason: FrameFault::Stale };
    assert_eq!(next(s, Event::Rejected(FrameFault::Stale)).0, s);
    let (s, a) = next(ServoState::Running, Event::Rejected(FrameFault::Invalid(2)));
    assert_eq!(
        (s, a),
        (ServoState::Degraded { missed: 1, reason: FrameFault::Invalid(2) }, Action::Repeat)
    );
}
