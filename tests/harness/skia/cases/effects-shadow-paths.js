// Shadows of a filled arc and a rotated stroke: translucent shadowColor, globalAlpha, offsets
// in device pixels whatever the transform.
// frames: 0
c.width=400;c.height=300
x.shadowColor='rgba(200,0,80,.6)';x.shadowBlur=10;x.shadowOffsetX=30;x.shadowOffsetY=-20;x.globalAlpha=.7
x.beginPath();x.arc(120,200,60,0,7);x.fill()
x.translate(280,150);x.rotate(.5);x.lineWidth=9;x.strokeStyle='#080';x.strokeRect(-40,-30,80,60)
