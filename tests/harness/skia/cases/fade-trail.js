// The fading-trail idiom: a translucent white fill each frame over what was drawn before.
// frames: 0,1,30,60,120
// expect: 0 970 510 0 0 0 255
x.fillStyle=R(255,255,255,.1);x.fillRect(0,0,1920,1080);x.fillStyle='#000';x.fillRect(960+S(t)*500,500,40,40)
