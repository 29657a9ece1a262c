// drawImage of the canvas onto itself: a zoom feedback loop that accumulates across frames.
// frames: 0,1,10,30,60
x.globalAlpha=.9;x.drawImage(c,-20,-10,1960,1100);x.globalAlpha=1
x.fillStyle=R(128+S(t)*127,128+C(t)*127,200);x.fillRect(900+S(t*3)*400,500+C(t*2)*300,60,60)
