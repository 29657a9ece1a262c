// x.filter on shapes: blur() of rects and arcs, and the colour filters, alone and chained.
// frames: 0
c.width=400;c.height=300
x.fillStyle='#08f';x.filter='blur(5px)';x.fillRect(50,20,100,60)
x.filter='blur(12px)';x.beginPath();x.arc(300,50,40,0,7);x.fill()
x.filter='none';x.fillStyle='#f00';x.fillRect(0,100,400,30)
x.filter='invert(1) blur(2px)';x.fillRect(20,110,100,80)
x.filter='brightness(50%) contrast(2)';x.fillStyle='#4a8';x.fillRect(150,110,100,80)
x.filter='hue-rotate(90deg) saturate(3)';x.fillRect(280,110,100,80)
x.filter='grayscale(1)';x.fillStyle='#e43';x.fillRect(20,210,100,80)
x.filter='sepia(.5) opacity(.5)';x.fillRect(150,210,100,80)
