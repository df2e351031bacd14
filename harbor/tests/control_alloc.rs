//! A controller evaluation allocates nothing: counted by a global allocator in this test
//! binary (its only test, so no other thread allocates meanwhile).

use harbor::control::{
    AxisMove, Controller, DriveLimits, InputLimit, Lqr, Pd, PdTerm, Prescribed, Shaped, Shaper,
    ShipFeedforward, Trapezoid,
};
use nalgebra::DMatrix;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluations_do_not_allocate() {
    let k = DMatrix::from_fn(2, 6, |i, j| (i + 2 * j) as f64 * 1e3);
    let w = 1.107;
    let profile = Arc::new(Shaped::new(
        Trapezoid::new(0.0, 10.0, 15.0, 2.0).unwrap(),
        Shaper::zvd(w, 0.0).unwrap(),
    ));
    let mv = AxisMove::new(vec![0.0; 6], 2, 0, profile)
        .unwrap()
        .with_force_feedforward(0, 26000.0)
        .unwrap();
    let limits = DriveLimits {
        inputs: vec![
            InputLimit::force_and_travel("f_y", 4e4, 0, -10.0, 10.0),
            InputLimit::force("f_x", 1e5),
        ],
    };
    let ff = ShipFeedforward::new(DMatrix::from_element(2, 9, 100.0), 3).unwrap();
    let mut lqr = Lqr::new(k, limits.clone())
        .unwrap()
        .with_reference(Arc::new(mv))
        .unwrap()
        .with_ship_feedforward(ff)
        .unwrap();
    let mut pd = Pd::new(
        3,
        vec![PdTerm {
            input: 0,
            coordinate: 0,
            kp: 1e4,
            kd: 2e4,
            set_point: 5.0,
        }],
        limits,
    )
    .unwrap();
    let (s, sd, sdd) = ([0.01, 0.02, 0.03], [0.0; 3], [0.1; 3]);
    let ship = Prescribed {
        s: &s,
        s_d: &sd,
        s_dd: &sdd,
    };
    let mut u = [0.0; 2];
    let x = [1.0, 0.1, 0.0, 0.5, 0.0, 0.0];
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let mut sum = 0.0;
    for i in 0..10_000 {
        let t = i as f64 * 0.002;
        lqr.evaluate(t, &x, Some(&ship), &mut u).unwrap();
        sum += u[0] + u[1];
        pd.evaluate(t, &x, None, &mut u).unwrap();
        sum += u[0];
    }
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "allocations during 20000 evaluations");
}
