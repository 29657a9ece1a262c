// The default dweet written out longer, compared with the Rust port `default`.
// port: default
// frames: 0,1,17,30,45,60,90,120
c.width = 1920
for (var bar = 0; bar < 9; bar++) {
  x.fillRect(400 + bar * 100 + Math.sin(t) * 300, 400, 50, 200)
}
