// Blurred, offset shadows of rects (the rect fast path), at whole and fractional positions.
// frames: 0
c.width=400;c.height=300
x.shadowColor='#0af';x.shadowBlur=20;x.shadowOffsetX=15;x.shadowOffsetY=25;x.fillStyle='#f80'
x.fillRect(40,30,120,80);x.fillRect(230.5,60.25,90,50)
x.shadowColor='#000';x.shadowBlur=6;x.shadowOffsetX=5;x.shadowOffsetY=5;x.fillStyle='#fff'
for(i=0;i<20;i++)x.fillRect(10+i*19,150+i*7,12,12)
