fn main() {
    println!("indoorload");
}
