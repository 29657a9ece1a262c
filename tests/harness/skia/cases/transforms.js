// translate, rotate, scale, save/restore, setTransform, resetTransform with rects and paths.
// frames: 0,30,60
// expect: 0 965 545 255 0 0 255
c.width=1920
x.save();x.translate(960,540);x.fillStyle='red';x.fillRect(0,0,10,10)
for(i=0;i<12;i++){x.rotate(Math.PI/6+t/10);x.fillStyle=R(i*20,100,200,.6);x.fillRect(50,-10,300,20)}
x.restore()
x.setTransform(1,.3,-.2,1,100,100);x.fillStyle='#0a0';x.fillRect(0,0,200,200)
x.resetTransform();x.scale(3,2);x.beginPath();x.moveTo(500,400);x.lineTo(550,450+S(t)*20);x.lineTo(480,470);x.fill()
x.setTransform(2,0,0,2,0,0);x.lineWidth=2;x.strokeRect(800,400,50,60)
