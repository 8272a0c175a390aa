use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor, TensorData};
fn main() {
    let d = Device::flex();
    for _ in 0..3 {
        let z = Tensor::<4>::random([1, 288, 104, 104], Distribution::Default, &d);
        let s = Instant::now();
        let data = z.into_data();
        let t1 = s.elapsed().as_secs_f64() * 1e3;
        let s = Instant::now();
        let sl = data.as_slice::<f32>().unwrap();
        let x = sl[5];
        let t2 = s.elapsed().as_secs_f64() * 1e3;
        let s = Instant::now();
        let t = Tensor::<4>::from_data(data, &d);
        let t3 = s.elapsed().as_secs_f64() * 1e3;
        let s = Instant::now();
        let v = vec![0.0f32; 288 * 104 * 104];
        let t4 = s.elapsed().as_secs_f64() * 1e3;
        let s = Instant::now();
        let t5 = Tensor::<4>::from_data(TensorData::new(v, [1, 288, 104, 104]), &d);
        let t6 = s.elapsed().as_secs_f64() * 1e3;
        println!("into_data {t1:.3} as_slice {t2:.3} from_data {t3:.3} vec {t4:.3} from_vec {t6:.3} {x} {:?} {:?}", t.dims(), t5.dims());
    }
}
