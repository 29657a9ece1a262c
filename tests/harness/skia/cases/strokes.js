// Strokes: caps, joins, miter limit, wide and thin lines, strokeRect, closePath.
// frames: 0,30
// expect: 0 110 100 0 0 0 255
c.width=1920
caps=['butt','round','square'];joins=['miter','round','bevel']
for(i=0;i<3;i++)for(j=0;j<3;j++){x.lineCap=caps[i];x.lineJoin=joins[j];x.lineWidth=10+i*10
x.beginPath();x.moveTo(100+j*600,100+i*300);x.lineTo(400+j*600,150+i*300+S(t)*50);x.lineTo(200+j*600,300+i*300);x.stroke()}
x.lineWidth=1;x.strokeStyle=R(255,0,0,.6);for(i=0;i<50;i++){x.beginPath();x.moveTo(1800,i*20);x.lineTo(1900,i*21+t*9);x.stroke()}
x.miterLimit=2;x.lineJoin='miter';x.lineWidth=20;x.strokeStyle='#08f';x.beginPath();x.moveTo(1700,900);x.lineTo(1750,1000);x.lineTo(1800,900);x.stroke()
x.lineWidth=3;x.strokeRect(1650.5,700.5,200,100)
x.beginPath();x.moveTo(1650,600);x.lineTo(1850,600);x.lineTo(1750,500);x.closePath();x.lineWidth=.5;x.stroke()
