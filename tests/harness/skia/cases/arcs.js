// Arcs: full discs, partial arcs (both directions), arcs joined to lines, ellipses, fill and stroke.
// frames: 0,1,30
// expect: 0 200 200 0 0 255 255
c.width=1920
x.fillStyle='#00f';x.beginPath();x.arc(200,200,100,0,Math.PI*2);x.fill()
x.beginPath();x.moveTo(600,300);x.arc(600,300,150,t,t+2);x.closePath();x.fillStyle=R(200,50,0,.7);x.fill()
x.beginPath();x.arc(1000,300,150,t,t+4,true);x.lineWidth=12;x.stroke()
x.beginPath();x.ellipse(1500,300,200,80,t,0,Math.PI*2);x.strokeStyle='green';x.lineWidth=5;x.stroke()
for(i=0;i<40;i++){x.beginPath();x.arc(100+i*45,800+S(i+t)*100,20+i/2,0,i/6);x.lineTo(100+i*45,800);x.fillStyle=`hsl(${i*9},80%,50%)`;x.fill()}
