// A clip limits the shadow as it limits the shape: the shadows cast right of x = 200 are cut.
// frames: 0
// expect: 0 240 140 0 0 255 255
c.width=400;c.height=300
x.fillStyle='#00f';x.fillRect(0,0,400,300)
x.beginPath();x.rect(0,0,200,300);x.clip()
x.shadowColor='#f00';x.shadowBlur=8;x.shadowOffsetX=60;x.fillStyle='#0f0'
x.fillRect(100,100,80,80);x.beginPath();x.arc(120,250,30,0,7);x.fill()
