// A large shadowBlur that changes every frame (as dweet 18044 does): Skia's three-box windows.
// frames: 0,1,30
c.width=600;c.height=400
x.shadowColor='#0af';x.shadowBlur=99-C(t*3)*50;x.fillRect(150,100,300,200)
x.shadowBlur=4+frame%40;x.beginPath();x.arc(80,320,40,0,7);x.fill()
