use super::spans_of;

#[test]
fn spans_count_from_the_first_stamp_in_device_nanoseconds() {
    let names = vec![("light".to_string(), false), ("copy".to_string(), true)];
    let base = u64::MAX - 10; // the counter wraps between the two spans
    let raw = [base, base + 4, base + 6, 5];
    let spans = spans_of(&names, &raw, 2.5);
    assert_eq!((spans[0].start_ns, spans[0].end_ns), (0.0, 10.0));
    assert_eq!((spans[1].start_ns, spans[1].end_ns), (15.0, 40.0));
    assert!(spans[1].copy && !spans[0].copy);
}
